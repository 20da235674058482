/** @brief Where tests find the package sources, the program and the shared real data. */
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace ins_ndt_fdie::test {

inline std::string sourceDir() { return INS_NDT_FDIE_SOURCE_DIR; }

/** ../shared/data beside the repository, or $INS_NDT_FDIE_SHARED_DATA. */
inline std::string sharedDataDir() {
  if (const char* env = std::getenv("INS_NDT_FDIE_SHARED_DATA")) return env;
  return sourceDir() + "/../shared/data";
}

inline bool exists(const std::string& path) { return std::filesystem::exists(path); }

inline std::string programPath() { return INS_NDT_FDIE_PROGRAM; }

}  // namespace ins_ndt_fdie::test
