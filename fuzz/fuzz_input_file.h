/** @brief The fuzz input as a file, for readers that open a path (bags, rawlogs). */
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace ins_ndt_fdie::fuzz {

/** Writes the bytes to a per-process file in /tmp (overwritten by the next input). */
inline std::string writeInputFile(const uint8_t* data, size_t size, const std::string& suffix) {
  const std::string path = "/tmp/ins_ndt_fdie_fuzz_" + std::to_string(getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace ins_ndt_fdie::fuzz
