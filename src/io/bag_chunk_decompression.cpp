/** @brief decompressBagChunk: lz4 (roslz4 stream) and bz2 chunks, decompressed in steps. */
#include "bag_chunk_decompression.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <vector>

namespace ins_ndt_fdie {
namespace {

constexpr size_t kStepBytes = 64 * 1024;  ///< bz2 output produced per decompression step
/** roslz4 decompresses a whole block per step: the largest block (block size id 7) must fit. */
constexpr size_t kLz4MaxBlockBytes = 4 * 1024 * 1024;

/** Step results: an error or a step that neither read nor wrote (the input ended early). */
constexpr int kFailed = -1;
constexpr int kMore = 0;
constexpr int kEnd = 1;

/** Runs `step` (which fills a window of `window_bytes` and says how much) to the stream's end. */
template <class Step>
std::optional<std::string> decompressInSteps(uint32_t size, size_t window_bytes, Step step) {
  std::string out;
  std::vector<char> window(std::max<size_t>(window_bytes, 1));
  while (true) {
    size_t produced = 0;
    const int state = step(window.data(), window.size(), produced);
    if (state == kFailed) return std::nullopt;
    if (produced > size - out.size()) return std::nullopt;  // more than the header says
    out.append(window.data(), produced);
    if (state == kEnd) break;
  }
  if (out.size() != size) return std::nullopt;
  return out;
}

std::optional<std::string> decompressLz4(const std::string& data, uint32_t size) {
  roslz4_stream stream{};
  std::string input = data;  // roslz4 takes a non-const input pointer
  stream.input_next = input.data();
  stream.input_left = static_cast<int>(input.size());
  if (roslz4_decompressStart(&stream) != ROSLZ4_OK) return std::nullopt;
  // A valid block decompresses to at most what is left of `size` (or the largest block).
  const size_t window_bytes = std::min<size_t>(kLz4MaxBlockBytes, size);
  auto out = decompressInSteps(
      size, window_bytes, [&stream](char* window, size_t bytes, size_t& produced) {
        stream.output_next = window;
        stream.output_left = static_cast<int>(bytes);
        const int input_before = stream.input_left;
        const int rc = roslz4_decompress(&stream);
        produced = bytes - static_cast<size_t>(stream.output_left);
        if (rc == ROSLZ4_STREAM_END) return kEnd;
        const bool progress = produced > 0 || stream.input_left != input_before;
        return rc == ROSLZ4_OK && progress ? kMore : kFailed;
      });
  roslz4_decompressEnd(&stream);
  return out;
}

std::optional<std::string> decompressBz2(const std::string& data, uint32_t size) {
  bz_stream stream{};
  std::string input = data;
  stream.next_in = input.data();
  stream.avail_in = static_cast<unsigned int>(input.size());
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) return std::nullopt;
  auto out =
      decompressInSteps(size, kStepBytes, [&stream](char* window, size_t bytes, size_t& produced) {
        stream.next_out = window;
        stream.avail_out = static_cast<unsigned int>(bytes);
        const unsigned int input_before = stream.avail_in;
        const int rc = BZ2_bzDecompress(&stream);
        produced = bytes - stream.avail_out;
        if (rc == BZ_STREAM_END) return kEnd;
        const bool progress = produced > 0 || stream.avail_in != input_before;
        return rc == BZ_OK && progress ? kMore : kFailed;
      });
  BZ2_bzDecompressEnd(&stream);
  return out;
}

}  // namespace

std::optional<std::string> decompressBagChunk(const std::string& compression,
                                              const std::string& data, uint32_t size) {
  if (compression == "none") {
    if (data.size() != size) return std::nullopt;
    return data;
  }
  if (compression == "lz4") return decompressLz4(data, size);
  if (compression == "bz2") return decompressBz2(data, size);
  return std::nullopt;
}

}  // namespace ins_ndt_fdie
