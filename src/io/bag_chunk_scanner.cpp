/** @brief BagChunkScanner: a bag's chunks read in file order, without the index. */
#include "bag_chunk_scanner.h"

#include "bag_chunk_decompression.h"

#include <cstring>

namespace ins_ndt_fdie {
namespace {

constexpr uint8_t kOpMessageData = 0x02;
constexpr uint8_t kOpChunk = 0x05;
constexpr uint8_t kOpConnection = 0x07;
const std::string kMagic = "#ROSBAG V2.0\n";

/** The name=value fields of a record header (values are raw bytes). */
std::map<std::string, std::string> headerFields(const uint8_t* data, size_t size) {
  std::map<std::string, std::string> fields;
  size_t at = 0;
  while (size - at >= 4) {
    uint32_t length = 0;
    std::memcpy(&length, data + at, 4);
    at += 4;
    if (length > size - at) break;
    const std::string field(reinterpret_cast<const char*>(data + at), length);
    at += length;
    const size_t eq = field.find('=');
    if (eq != std::string::npos) fields[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return fields;
}

uint32_t u32Field(const std::map<std::string, std::string>& fields, const std::string& name) {
  uint32_t value = 0;
  auto it = fields.find(name);
  if (it != fields.end() && it->second.size() >= 4) std::memcpy(&value, it->second.data(), 4);
  return value;
}

/** One record (header bytes, data bytes) of a byte range; false when it does not fit. */
bool nextRecord(const uint8_t* data, size_t size, size_t& at,
                std::map<std::string, std::string>& header, const uint8_t*& record_data,
                uint32_t& record_size) {
  uint32_t header_length = 0;
  if (size - at < 4) return false;
  std::memcpy(&header_length, data + at, 4);
  if (header_length > size - at - 4) return false;
  header = headerFields(data + at + 4, header_length);
  at += 4 + header_length;
  if (size - at < 4) return false;
  std::memcpy(&record_size, data + at, 4);
  if (record_size > size - at - 4) return false;
  record_data = data + at + 4;
  at += 4 + record_size;
  return true;
}

}  // namespace

BagChunkScanner::BagChunkScanner(const std::string& path)
    : file_(path, std::ios::binary | std::ios::ate) {
  if (!file_) {
    stop_reason_ = "cannot open the file", at_end_ = true;
    return;
  }
  size_ = static_cast<uint64_t>(file_.tellg());
  std::string magic(kMagic.size(), '\0');
  file_.seekg(0);
  if (!file_.read(magic.data(), static_cast<std::streamsize>(magic.size())) || magic != kMagic) {
    stop_reason_ = "not a ROS bag of format 2.0", at_end_ = true;
    return;
  }
  position_ = kMagic.size();
}

std::optional<RawBagMessage> BagChunkScanner::next() {
  while (next_pending_ >= pending_.size()) {
    pending_.clear(), next_pending_ = 0;
    if (at_end_ || !readNextChunk()) {
      at_end_ = true;
      return std::nullopt;
    }
  }
  return std::move(pending_[next_pending_++]);
}

bool BagChunkScanner::readNextChunk() {
  while (position_ < size_) {
    uint32_t header_length = 0, data_length = 0;
    file_.seekg(static_cast<std::streamoff>(position_));
    if (size_ - position_ < 4 || !file_.read(reinterpret_cast<char*>(&header_length), 4) ||
        header_length > size_ - position_ - 4) {
      stop_reason_ = "the file is cut inside a record at byte " + std::to_string(position_);
      return false;
    }
    std::vector<uint8_t> header(header_length);
    file_.read(reinterpret_cast<char*>(header.data()), header_length);
    const uint64_t data_at = position_ + 4 + header_length;
    if (size_ - data_at < 4 || !file_.read(reinterpret_cast<char*>(&data_length), 4) ||
        data_length > size_ - data_at - 4) {
      stop_reason_ = "the file is cut inside a record at byte " + std::to_string(position_);
      return false;
    }
    const auto fields = headerFields(header.data(), header.size());
    const auto op = fields.find("op");
    const uint64_t record_start = position_;
    position_ = data_at + 4 + data_length;
    if (op == fields.end() || op->second.size() != 1 || op->second[0] != kOpChunk) continue;
    std::string data(data_length, '\0');
    file_.read(data.data(), data_length);
    const auto compression = fields.find("compression");
    const auto chunk = compression == fields.end() ? std::nullopt
                                                   : decompressBagChunk(compression->second, data,
                                                                        u32Field(fields, "size"));
    if (!chunk) {
      stop_reason_ = "the chunk at byte " + std::to_string(record_start) + " does not decompress";
      return false;
    }
    parseChunkRecords(std::vector<uint8_t>(chunk->begin(), chunk->end()));
    if (!pending_.empty()) return true;
  }
  return false;
}

void BagChunkScanner::parseChunkRecords(const std::vector<uint8_t>& chunk) {
  size_t at = 0;
  std::map<std::string, std::string> header;
  const uint8_t* data = nullptr;
  uint32_t size = 0;
  while (nextRecord(chunk.data(), chunk.size(), at, header, data, size)) {
    const std::string op = header["op"];
    if (op.size() != 1) continue;
    if (op[0] == kOpConnection) {
      const auto connection = headerFields(data, size);
      auto field = [&connection](const char* name) {
        auto it = connection.find(name);
        return it == connection.end() ? std::string() : it->second;
      };
      connections_[u32Field(header, "conn")] = {header["topic"], field("type"), field("md5sum")};
    } else if (op[0] == kOpMessageData) {
      auto connection = connections_.find(u32Field(header, "conn"));
      if (connection == connections_.end() || header["time"].size() != 8) continue;
      uint32_t sec = 0, nsec = 0;
      std::memcpy(&sec, header["time"].data(), 4);
      std::memcpy(&nsec, header["time"].data() + 4, 4);
      RawBagMessage m{connection->second.topic, connection->second.datatype,
                      connection->second.md5sum, sec + 1e-9 * nsec,
                      std::vector<uint8_t>(data, data + size)};
      pending_.push_back(std::move(m));
    }
  }
}

}  // namespace ins_ndt_fdie
