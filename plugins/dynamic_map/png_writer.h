/** @brief Minimal PNG encoder (8-bit RGB, zlib deflate): map top views without an image library. */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** Writes width x height RGB pixels (row-major, top row first); throws naming the path. */
void writeRgbPng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace ins_ndt_fdie
