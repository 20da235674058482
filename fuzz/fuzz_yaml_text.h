/** @brief YAML text of a fuzz input, parsed as every loader of the project parses its files. */
#pragma once

#include <mrpt/containers/yaml.h>

#include <cstdint>
#include <optional>
#include <string>

namespace ins_ndt_fdie::fuzz {

/** The parsed input, or nullopt when it is not YAML at all (MRPT's parser reports that). */
inline std::optional<mrpt::containers::yaml> parseYaml(const uint8_t* data, size_t size) {
  try {
    return mrpt::containers::yaml::FromText(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace ins_ndt_fdie::fuzz
