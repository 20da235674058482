/**
 * @brief bagRecordLengthError: the records of a bag checked the way rosbag will read them: every
 * length against the file, every record header's fields against their header, every chunk's
 * records against the chunk, and the index (file header, index data, chunk info) against the
 * records it points to. rosbag trusts each of these and reads (or allocates) what they claim.
 */
#include "bag_file_check.h"

#include "bag_chunk_decompression.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

/** Record headers hold a few short fields (op, conn, topic, ...); larger is corrupt. */
constexpr uint32_t kMaxRecordHeaderBytes = 1u << 20;
constexpr char kOpMessageData = 0x02;
constexpr char kOpFileHeader = 0x03;
constexpr char kOpIndexData = 0x04;
constexpr char kOpChunk = 0x05;
constexpr char kOpChunkInfo = 0x06;
constexpr size_t kIndexEntryBytes = 12;  ///< index data version 1: time (8 bytes), offset (4)

using Fields = std::map<std::string, std::string>;

/** The header's fields (each a 4-byte length and that many bytes, all inside the header). */
std::string parseHeaderFields(const std::string& header, const std::string& where, Fields& fields) {
  for (size_t offset = 0; offset < header.size();) {
    uint32_t field = 0;
    if (header.size() - offset < 4)
      return "a field length of the record header " + where + " is cut by the header's end";
    std::memcpy(&field, header.data() + offset, 4);
    offset += 4;
    if (field > header.size() - offset)
      return "a field of the record header " + where + " claims " + std::to_string(field) +
             " bytes, the header has " + std::to_string(header.size() - offset) + " left";
    const std::string text = header.substr(offset, field);
    const size_t eq = text.find('=');
    if (eq != std::string::npos) fields[text.substr(0, eq)] = text.substr(eq + 1);
    offset += field;
  }
  return "";
}

template <class T>
T fieldValue(const Fields& fields, const char* name) {
  T value = 0;
  const auto it = fields.find(name);
  if (it != fields.end() && it->second.size() == sizeof(T))
    std::memcpy(&value, it->second.data(), sizeof(T));
  return value;
}

char opOf(const Fields& fields) {
  const auto op = fields.find("op");
  return op != fields.end() && op->second.size() == 1 ? op->second[0] : 0;
}

/** The offsets of a chunk's message records, once each of its records fits in the chunk. */
std::string chunkMessageOffsets(const std::string& chunk, uint64_t chunk_start,
                                std::set<uint32_t>& offsets) {
  const std::string where = "in the chunk at byte " + std::to_string(chunk_start);
  for (size_t at = 0; at < chunk.size();) {
    uint32_t header_length = 0, data_length = 0;
    if (chunk.size() - at < 4) return "a record " + where + " is cut by the chunk's end";
    std::memcpy(&header_length, chunk.data() + at, 4);
    if (header_length > chunk.size() - at - 4 || chunk.size() - at - 4 - header_length < 4)
      return "a record header " + where + " claims more bytes than the chunk has";
    Fields fields;
    const std::string field_error =
        parseHeaderFields(chunk.substr(at + 4, header_length), where, fields);
    if (!field_error.empty()) return field_error;
    std::memcpy(&data_length, chunk.data() + at + 4 + header_length, 4);
    const size_t data_at = at + 8 + header_length;
    if (data_length > chunk.size() - data_at)
      return "a record's data " + where + " claims more bytes than the chunk has";
    if (opOf(fields) == kOpMessageData) offsets.insert(static_cast<uint32_t>(at));
    at = data_at + data_length;
  }
  return "";
}

/** The top-level records of a 2.0 bag and what the index says about them. */
class BagRecordWalk {
 public:
  BagRecordWalk(std::ifstream& file, uint64_t size) : file_(file), size_(size) {}

  std::string walk(uint64_t position) {
    while (position < size_) {
      const std::string error = record(position);
      if (!error.empty()) return error;
    }
    if (index_pos_ != 0 && index_pos_ != size_ && !record_starts_.count(index_pos_))
      return "the file header's index_pos " + std::to_string(index_pos_) +
             " is not the start of a record";
    for (uint64_t chunk_pos : chunk_positions_)
      if (!chunk_starts_.count(chunk_pos))
        return "a chunk info's chunk_pos " + std::to_string(chunk_pos) +
               " is not the start of a chunk";
    return "";
  }

 private:
  /** `length` bytes at `position` (which the caller checked against the file). */
  std::string bytesAt(uint64_t position, uint32_t length) {
    std::string bytes(length, '\0');
    file_.seekg(static_cast<std::streamoff>(position));
    file_.read(bytes.data(), static_cast<std::streamsize>(length));
    return bytes;
  }

  /** A 4-byte length at `position` and that many bytes after it, inside the file. */
  std::string lengthAt(uint64_t& position, const char* part, uint32_t& length) {
    if (size_ - position < 4)
      return std::string("the file ends inside a record's ") + part + " length at byte " +
             std::to_string(position);
    const std::string bytes = bytesAt(position, 4);
    std::memcpy(&length, bytes.data(), 4);
    position += 4;
    if (length > size_ - position)
      return "a record's " + std::string(part) + " at byte " + std::to_string(position) +
             " claims " + std::to_string(length) + " bytes, the file has " +
             std::to_string(size_ - position) + " left";
    return "";
  }

  std::string record(uint64_t& position) {
    const uint64_t start = position;
    record_starts_.insert(start);
    uint32_t header_length = 0, data_length = 0;
    std::string error = lengthAt(position, "header", header_length);
    if (!error.empty()) return error;
    if (header_length > kMaxRecordHeaderBytes)
      return "a record header at byte " + std::to_string(position) + " claims " +
             std::to_string(header_length) + " bytes (more than " +
             std::to_string(kMaxRecordHeaderBytes) + ")";
    Fields fields;
    error = parseHeaderFields(bytesAt(position, header_length),
                              "at byte " + std::to_string(position), fields);
    if (!error.empty()) return error;
    position += header_length;
    error = lengthAt(position, "data", data_length);
    if (!error.empty()) return error;
    const uint64_t data_at = position;
    position += data_length;
    return recordContent(start, fields, data_at, data_length);
  }

  std::string recordContent(uint64_t start, const Fields& fields, uint64_t data_at,
                            uint32_t data_length) {
    switch (opOf(fields)) {
      case kOpFileHeader:
        index_pos_ = fieldValue<uint64_t>(fields, "index_pos");
        return "";
      case kOpChunkInfo:
        chunk_positions_.push_back(fieldValue<uint64_t>(fields, "chunk_pos"));
        return "";
      case kOpChunk: {
        chunk_starts_.insert(start);
        chunk_offsets_.clear();
        const auto compression = fields.find("compression");
        const auto chunk =
            decompressBagChunk(compression == fields.end() ? "" : compression->second,
                               bytesAt(data_at, data_length), fieldValue<uint32_t>(fields, "size"));
        if (!chunk)
          return "the chunk at byte " + std::to_string(start) +
                 " does not decompress to the size of its header";
        return chunkMessageOffsets(*chunk, start, chunk_offsets_);
      }
      case kOpIndexData:
        return indexDataError(start, fields, bytesAt(data_at, data_length));
      default:
        return "";
    }
  }

  /** Every index entry must point at a message record of the chunk before it. */
  std::string indexDataError(uint64_t start, const Fields& fields, const std::string& data) {
    const std::string where = "the index data at byte " + std::to_string(start);
    const uint64_t count = fieldValue<uint32_t>(fields, "count");
    if (count * kIndexEntryBytes > data.size())
      return where + " claims " + std::to_string(count) + " entries, its data has fewer";
    for (uint64_t i = 0; i < count; ++i) {
      uint32_t offset = 0;
      std::memcpy(&offset, data.data() + i * kIndexEntryBytes + 8, 4);
      if (!chunk_offsets_.count(offset))
        return where + " points at byte " + std::to_string(offset) +
               " of its chunk, where no message record starts";
    }
    return "";
  }

  std::ifstream& file_;
  const uint64_t size_;
  std::set<uint64_t> record_starts_;
  std::set<uint64_t> chunk_starts_;
  std::set<uint32_t> chunk_offsets_;  ///< message records of the last chunk walked
  std::vector<uint64_t> chunk_positions_;
  uint64_t index_pos_ = 0;
};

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
  return BagRecordWalk(file, size).walk(line_end + 1);
}

}  // namespace ins_ndt_fdie
