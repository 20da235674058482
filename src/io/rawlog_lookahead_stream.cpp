/** @brief RawlogLookaheadStream: a gzip/plain rawlog stream with buffered look-ahead. */
#include "rawlog_lookahead_stream.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {
constexpr size_t kChunkBytes = 64 * 1024;  ///< read size of the file and probe handles
}

bool RawlogLookaheadStream::open(const std::string& path, std::string& error) {
  path_ = path;
  std::ifstream raw(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  raw.read(reinterpret_cast<char*>(magic), sizeof(magic));
  compressed_ = magic[0] == 0x1f && magic[1] == 0x8b;  // the gzip signature
  if (!file_.open(path, error)) return false;
  file_bytes_ = file_.getTotalBytesCount();
  return true;
}

bool RawlogLookaheadStream::fill(uint64_t count) {
  std::array<uint8_t, kChunkBytes> chunk;
  while (ahead_.size() < count) {
    const size_t wanted = std::min<uint64_t>(chunk.size(), count - ahead_.size());
    const size_t got = file_.Read(chunk.data(), wanted);
    if (got == 0) return false;
    ahead_.insert(ahead_.end(), chunk.begin(), chunk.begin() + got);
  }
  return true;
}

bool RawlogLookaheadStream::peek(uint64_t offset, void* out, size_t count) {
  if (!fill(offset + count)) return false;
  std::copy_n(ahead_.begin() + offset, count, static_cast<uint8_t*>(out));
  return true;
}

bool RawlogLookaheadStream::hasBytes(uint64_t count) {
  if (count <= ahead_.size()) return true;
  const uint64_t end = position_ + count;  // the file must hold this many bytes
  if (!compressed_) return end <= file_bytes_;
  if (end <= probe_position_) return true;
  if (!probe_open_) {
    std::string error;
    if (!probe_.open(path_, error)) return false;
    probe_open_ = true;
  }
  std::array<uint8_t, kChunkBytes> discard;
  while (probe_position_ < end) {
    const size_t wanted = std::min<uint64_t>(discard.size(), end - probe_position_);
    const size_t got = probe_.Read(discard.data(), wanted);
    if (got == 0) return false;
    probe_position_ += got;
  }
  return true;
}

size_t RawlogLookaheadStream::Read(void* buffer, size_t count) {
  auto* out = static_cast<uint8_t*>(buffer);
  const size_t from_buffer = std::min(count, ahead_.size());
  std::copy_n(ahead_.begin(), from_buffer, out);
  ahead_.erase(ahead_.begin(), ahead_.begin() + from_buffer);
  size_t done = from_buffer;
  while (done < count) {
    const size_t got = file_.Read(out + done, count - done);
    if (got == 0) break;
    done += got;
  }
  position_ += done;
  return done;
}

size_t RawlogLookaheadStream::Write(const void*, size_t) {
  throw std::logic_error("RawlogLookaheadStream is read-only");
}

uint64_t RawlogLookaheadStream::Seek(int64_t, TSeekOrigin) {
  throw std::logic_error("RawlogLookaheadStream cannot seek");
}

uint64_t RawlogLookaheadStream::getTotalBytesCount() const { return file_.getTotalBytesCount(); }

}  // namespace ins_ndt_fdie
