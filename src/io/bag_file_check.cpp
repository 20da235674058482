/**
 * @brief bagRecordLengthError: the record lengths of a bag checked against its size, and the
 * fields of every record header against their header (rosbag copies a field's claimed length
 * without checking it against the header it parses).
 */
#include "bag_file_check.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace ins_ndt_fdie {
namespace {

/** Record headers hold a few short fields (op, conn, topic, ...); larger is corrupt. */
constexpr uint32_t kMaxRecordHeaderBytes = 1u << 20;

/** The header's fields: each a 4-byte length and that many bytes, all inside the header. */
std::string headerFieldError(std::ifstream& file, uint64_t start, uint32_t length) {
  if (length > kMaxRecordHeaderBytes)
    return "a record header at byte " + std::to_string(start) + " claims " +
           std::to_string(length) + " bytes (more than " + std::to_string(kMaxRecordHeaderBytes) +
           ")";
  std::string header(length, '\0');
  file.seekg(static_cast<std::streamoff>(start));
  if (!file.read(header.data(), static_cast<std::streamsize>(length)))
    return "cannot read the record header at byte " + std::to_string(start);
  for (uint64_t offset = 0; offset < length;) {
    uint32_t field = 0;
    if (length - offset < 4)
      return "a field length of the record header at byte " + std::to_string(start) +
             " is cut by the header's end";
    std::copy_n(header.data() + offset, 4, reinterpret_cast<char*>(&field));
    offset += 4;
    if (field > length - offset)
      return "a field of the record header at byte " + std::to_string(start) + " claims " +
             std::to_string(field) + " bytes, the header has " + std::to_string(length - offset) +
             " left";
    offset += field;
  }
  return "";
}

}  // namespace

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
      if (part == std::string("header")) {
        const std::string field_error = headerFieldError(file, position, length);
        if (!field_error.empty()) return field_error;
      }
      position += length;
    }
  }
  return "";
}

}  // namespace ins_ndt_fdie
