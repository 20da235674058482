/** @brief PNG encoder: signature, IHDR, one zlib-compressed IDAT, IEND (PNG spec, ISO 15948). */
#include "png_writer.h"

#include <zlib.h>

#include <fstream>
#include <stdexcept>

namespace ins_ndt_fdie {

namespace {

void appendBigEndian(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void appendChunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
  appendBigEndian(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + type_at, static_cast<uInt>(4 + data.size()));
  appendBigEndian(out, static_cast<uint32_t>(crc));
}

}  // namespace

void writeRgbPng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * height * 3)
    throw std::invalid_argument(path + ": PNG needs width * height * 3 bytes");
  std::vector<uint8_t> raw;  // each row: filter type 0, then the pixels
  raw.reserve(size_t(height) * (1 + 3 * width));
  for (int row = 0; row < height; ++row) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + size_t(row) * width * 3,
               rgb.begin() + size_t(row + 1) * width * 3);
  }
  uLongf compressed_size = compressBound(raw.size());
  std::vector<uint8_t> compressed(compressed_size);
  if (compress2(compressed.data(), &compressed_size, raw.data(), raw.size(), 6) != Z_OK)
    throw std::runtime_error(path + ": PNG compression failed");
  compressed.resize(compressed_size);
  std::vector<uint8_t> header;
  appendBigEndian(header, width);
  appendBigEndian(header, height);
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, no filter, no interlace
  std::vector<uint8_t> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  appendChunk(file, "IHDR", header);
  appendChunk(file, "IDAT", compressed);
  appendChunk(file, "IEND", {});
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), file.size());
  if (!out) throw std::runtime_error(path + ": cannot write the PNG");
}

}  // namespace ins_ndt_fdie
