/**
 * @brief Reads a bag's messages front to back, chunk by chunk, without its index: the way to the
 * messages of a bag cut mid-way (its index, at the end, is gone, so rosbag cannot open it).
 */
#pragma once

#include "bag_message_decoding.h"

#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/**
 * Iterates the message records of every complete chunk (format 2.0; uncompressed, lz4 or bz2
 * chunks). Stops at the first record that is cut or corrupt; stopReason() then says where.
 */
class BagChunkScanner {
 public:
  explicit BagChunkScanner(const std::string& path);
  /** The next message, or nullopt at the end of the readable part. */
  std::optional<RawBagMessage> next();
  /** "" while reading; at the end: why reading stopped ("" for a complete file). */
  const std::string& stopReason() const { return stop_reason_; }
  uint64_t readableBytes() const { return position_; }

 private:
  struct Connection {
    std::string topic, datatype, md5sum;
  };
  bool readNextChunk();
  void parseChunkRecords(const std::vector<uint8_t>& chunk);

  std::ifstream file_;
  uint64_t size_ = 0;
  uint64_t position_ = 0;
  std::string stop_reason_;
  bool at_end_ = false;
  std::map<uint32_t, Connection> connections_;
  std::vector<RawBagMessage> pending_;  ///< messages of the current chunk
  size_t next_pending_ = 0;
};

}  // namespace ins_ndt_fdie
