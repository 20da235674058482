/** @brief A rawlog input stream that can look at the bytes ahead of what has been read. */
#pragma once

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CStream.h>

#include <cstdint>
#include <deque>
#include <string>

namespace ins_ndt_fdie {

/**
 * A (plain or gzip) rawlog file as an MRPT stream whose next bytes can be inspected before
 * they are read: peek() buffers them, and Read() serves the buffer first. hasBytes() tells
 * whether the file holds at least N more bytes without buffering them: from the file size for
 * a plain file; a gzip file is decompressed ahead by a second handle that discards what it
 * reads (the file's own content bounds the work, never a length read from it).
 */
class RawlogLookaheadStream : public mrpt::io::CStream {
 public:
  /** Opens the file; false with `error` set when it cannot be opened. */
  bool open(const std::string& path, std::string& error);

  /** Copies `count` bytes at `offset` past the read position into `out`; false past the end. */
  bool peek(uint64_t offset, void* out, size_t count);
  /** Whether the file holds at least `count` bytes past the read position. */
  bool hasBytes(uint64_t count);
  /** No byte left to read. */
  bool atEnd() { return !hasBytes(1); }

  size_t Read(void* buffer, size_t count) override;
  size_t Write(const void* buffer, size_t count) override;
  uint64_t Seek(int64_t offset, TSeekOrigin origin) override;
  uint64_t getTotalBytesCount() const override;
  /** Bytes read so far (uncompressed). */
  uint64_t getPosition() const override { return position_; }

 private:
  /** Buffers bytes until `count` are ahead of the read position; false at the end of file. */
  bool fill(uint64_t count);

  std::string path_;
  bool compressed_ = false;             ///< gzip (else plain: its size is the byte count)
  uint64_t file_bytes_ = 0;             ///< the size of a plain file
  mrpt::io::CFileGZInputStream file_;   ///< the bytes read and buffered
  mrpt::io::CFileGZInputStream probe_;  ///< reads ahead for hasBytes(), opened on first use
  std::deque<uint8_t> ahead_;           ///< read from file_, not yet by Read()
  uint64_t position_ = 0;               ///< bytes given out by Read()
  uint64_t probe_position_ = 0;         ///< bytes the probe handle has read
  bool probe_open_ = false;
};

}  // namespace ins_ndt_fdie
