/** @brief bagRecordLengthError: the record lengths of a bag checked against its size. */
#include "bag_file_check.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace ins_ndt_fdie {

std::string bagRecordLengthError(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return "cannot open the file";
  const uint64_t size = static_cast<uint64_t>(file.tellg());
  // The version line as rosbag parses it ("#ROS%s V%d.%d": "#ROSBAC V2.0" is a 2.0 bag too).
  std::string first(static_cast<size_t>(std::min<uint64_t>(size, 256)), '\0');
  file.seekg(0);
  file.read(first.data(), static_cast<std::streamsize>(first.size()));
  const size_t line_end = first.find('\n');
  char name[257] = {};
  int major = 0, minor = 0;
  if (line_end == std::string::npos ||
      std::sscanf(first.substr(0, line_end).c_str(), "#ROS%256s V%d.%d", name, &major, &minor) !=
          3 ||
      major != 2 || minor != 0)
    return "";  // another format (or none): rosbag's own checks decide
  file.clear();
  uint64_t position = line_end + 1;
  while (position < size) {
    for (const char* part : {"header", "data"}) {
      uint32_t length = 0;
      file.seekg(static_cast<std::streamoff>(position));
      if (size - position < 4 || !file.read(reinterpret_cast<char*>(&length), 4))
        return std::string("the file ends inside a record's ") + part + " length at byte " +
               std::to_string(position);
      position += 4;
      if (length > size - position)
        return "a record's " + std::string(part) + " at byte " + std::to_string(position) +
               " claims " + std::to_string(length) + " bytes, the file has " +
               std::to_string(size - position) + " left";
      position += length;
    }
  }
  return "";
}

}  // namespace ins_ndt_fdie
