/** @brief YAML text parsed as every loader of the project parses its files. */
#pragma once

#include <ins_ndt_fdie/config.h>

#include <string>

namespace ins_ndt_fdie {

/**
 * Parses YAML text (what loadYamlFile does with a file's content); throws ConfigError naming
 * `context` on text that is not UTF-8 (with the byte: libfyaml, MRPT's parser, loops forever on
 * a directive line holding such a byte) or not YAML.
 */
mrpt::containers::yaml parseYamlText(const std::string& text, const std::string& context);

}  // namespace ins_ndt_fdie
