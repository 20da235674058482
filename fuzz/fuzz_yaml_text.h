/** @brief YAML text of a fuzz input, parsed as every loader of the project parses its files. */
#pragma once

#include <ins_ndt_fdie/yaml_text.h>

#include <mrpt/containers/yaml.h>

#include <cstdint>
#include <optional>
#include <string>

namespace ins_ndt_fdie::fuzz {

/** The parsed input, or nullopt when it is not YAML at all (a ConfigError of the parser). */
inline std::optional<mrpt::containers::yaml> parseYaml(const uint8_t* data, size_t size) {
  try {
    return parseYamlText(std::string(reinterpret_cast<const char*>(data), size), "fuzz input");
  } catch (const ConfigError&) {
    return std::nullopt;
  }
}

}  // namespace ins_ndt_fdie::fuzz
