/** @brief bagRecordLengthError: the record lengths of a bag checked against its size. */
#include "bag_file_check.h"

#include <cstdint>
#include <fstream>
#include <string>

namespace ins_ndt_fdie {

std::string bagRecordLengthError(const std::string& path) {
  static const std::string kMagic = "#ROSBAG V2.0\n";
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return "cannot open the file";
  const uint64_t size = static_cast<uint64_t>(file.tellg());
  std::string magic(kMagic.size(), '\0');
  file.seekg(0);
  if (!file.read(magic.data(), static_cast<std::streamsize>(magic.size())) || magic != kMagic)
    return "";  // another format (or none): rosbag's own checks decide
  uint64_t position = kMagic.size();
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
