/** @brief A bag chunk's records, decompressed with memory bounded by what they really hold. */
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ins_ndt_fdie {

/**
 * The records of a chunk (compression "none", "lz4" or "bz2"), or nullopt when the compression
 * is unknown, the data does not decompress, or it decompresses to another size than the chunk
 * header's `size`. The output grows as the data decompresses and stops past `size`: a corrupt
 * size costs no allocation of that size (rosbag allocates the size it reads).
 */
std::optional<std::string> decompressBagChunk(const std::string& compression,
                                              const std::string& data, uint32_t size);

}  // namespace ins_ndt_fdie
