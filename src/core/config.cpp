/** @brief Strict YAML parameter loading and writing (see config.h). */
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/yaml_text.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

using mrpt::containers::yaml;

std::string scalarText(const yaml::node_t& node) {
  try {
    return node.as<std::string>();
  } catch (const std::exception&) {
    try {
      std::ostringstream s;
      s.precision(17);
      s << node.as<double>();
      return s.str();
    } catch (const std::exception&) {
      return "<" + node.typeName() + ">";
    }
  }
}

/** Parses a whole string as a finite double; false on trailing characters. */
bool parseDouble(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  while (end && *end == ' ') ++end;
  return end && *end == '\0' && std::isfinite(out);
}

/**
 * The byte offset of the first byte that is not valid UTF-8 (overlong forms, surrogates and code
 * points past U+10FFFF included), or npos. YAML text is Unicode, and libfyaml (MRPT's parser)
 * loops forever on a directive line holding such a byte (found by fuzz_scenario_yaml).
 */
size_t firstInvalidUtf8(const std::string& text) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  for (size_t i = 0; i < text.size();) {
    const unsigned char lead = bytes[i];
    size_t length = 0;
    uint32_t code = 0;
    if (lead < 0x80) {
      ++i;
      continue;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2, code = lead & 0x1F;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3, code = lead & 0x0F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4, code = lead & 0x07;
    } else {
      return i;
    }
    if (text.size() - i < length) return i;
    for (size_t k = 1; k < length; ++k) {
      if ((bytes[i + k] & 0xC0) != 0x80) return i;
      code = (code << 6) | (bytes[i + k] & 0x3F);
    }
    const uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += length;
  }
  return std::string::npos;
}

std::string joinWords(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

}  // namespace

yaml parseYamlText(const std::string& text, const std::string& context) {
  const size_t invalid = firstInvalidUtf8(text);
  if (invalid != std::string::npos)
    throw ConfigError(context + ": not UTF-8 text (byte " + std::to_string(invalid) + ")");
  try {
    return yaml::FromText(text);
  } catch (const std::exception& e) {
    throw ConfigError(context + ": YAML syntax error: " + e.what());
  }
}

yaml loadYamlFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ConfigError(path + ": cannot open the file");
  std::stringstream text;
  text << f.rdbuf();
  return parseYamlText(text.str(), path);
}

yaml mergeYamlMaps(const yaml& base, const yaml& overrides) {
  yaml merged = yaml::Map();
  if (base.isMap()) merged = base;
  if (!overrides.isMap()) return merged;
  for (const auto& [key, value] : overrides.asMap()) {
    auto existing = merged.asMap().find(key);
    // Nested maps (parameter sections) merge key by key; anything else is replaced.
    if (existing != merged.asMap().end() && existing->second.isMap() && value.isMap()) {
      existing->second = mergeYamlMaps(yaml(existing->second), yaml(value)).node();
    } else {
      merged.asMap()[key] = value;
    }
  }
  return merged;
}

ParamLoader::ParamLoader(const yaml& node, std::string context)
    : node_(node), context_(std::move(context)) {
  if (node_.isNullNode()) node_ = yaml::Map();
  if (!node_.isMap()) throw ConfigError(context_ + ": expected a map of parameters");
}

void ParamLoader::fail(const std::string& key, const std::string& expected,
                       const std::string& got) const {
  throw ConfigError(context_ + ": key '" + key + "': expected " + expected + ", got '" + got + "'");
}

bool ParamLoader::fetch(const std::string& key, std::string& scalar_text) {
  consumed_.insert(key);
  if (!node_.has(key)) {
    missing_.push_back(key);
    return false;
  }
  const yaml::node_t& value = node_.asMap().at(yaml::node_t(key));
  if (!value.isScalar()) fail(key, "a single value", value.typeName());
  scalar_text = scalarText(value);
  return true;
}

void ParamLoader::number(const std::string& key, double& value, double min_value,
                         double max_value) {
  std::string text;
  if (!fetch(key, text)) return;
  double parsed = 0;
  std::ostringstream range;
  range << "a number in [" << min_value << ", " << max_value << "]";
  if (!parseDouble(text, parsed) || parsed < min_value || parsed > max_value)
    fail(key, range.str(), text);
  value = parsed;
}

void ParamLoader::integer(const std::string& key, int& value, int min_value, int max_value) {
  std::string text;
  if (!fetch(key, text)) return;
  double parsed = 0;
  const std::string expected =
      "an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
  if (!parseDouble(text, parsed) || parsed != std::floor(parsed) || parsed < min_value ||
      parsed > max_value)
    fail(key, expected, text);
  value = static_cast<int>(parsed);
}

void ParamLoader::boolean(const std::string& key, bool& value) {
  std::string text;
  if (!fetch(key, text)) return;
  if (text == "true" || text == "True" || text == "1") {
    value = true;
  } else if (text == "false" || text == "False" || text == "0") {
    value = false;
  } else {
    fail(key, "true or false", text);
  }
}

void ParamLoader::text(const std::string& key, std::string& value) {
  std::string text;
  if (fetch(key, text)) value = text;
}

void ParamLoader::choice(const std::string& key, std::string& value,
                         const std::vector<std::string>& allowed) {
  std::string text;
  if (!fetch(key, text)) return;
  for (const auto& a : allowed) {
    if (a == text) {
      value = text;
      return;
    }
  }
  fail(key, "one of {" + joinWords(allowed) + "}", text);
}

void ParamLoader::vector(const std::string& key, std::vector<double>& value, size_t length) {
  consumed_.insert(key);
  if (!node_.has(key)) {
    missing_.push_back(key);
    return;
  }
  const std::string expected = "a list of " + std::to_string(length) + " numbers";
  const yaml::node_t& node = node_.asMap().at(yaml::node_t(key));
  if (!node.isSequence()) fail(key, expected, node.typeName());
  const auto& seq = node.asSequence();
  if (seq.size() != length) fail(key, expected, std::to_string(seq.size()) + " items");
  std::vector<double> parsed(length);
  for (size_t i = 0; i < length; ++i) {
    const std::string text = seq[i].isScalar() ? scalarText(seq[i]) : seq[i].typeName();
    if (!parseDouble(text, parsed[i])) fail(key, expected, text);
  }
  value = parsed;
}

void ParamLoader::finish() const {
  std::vector<std::string> unknown;
  for (const auto& [key_node, value] : node_.asMap()) {
    const std::string key = scalarText(key_node);
    if (!consumed_.count(key)) unknown.push_back(key);
  }
  if (unknown.empty()) return;
  std::vector<std::string> known(consumed_.begin(), consumed_.end());
  throw ConfigError(context_ + ": unknown key(s) {" + joinWords(unknown) + "}; known keys: {" +
                    joinWords(known) + "}");
}

void ParamWriter::number(const std::string& key, double& value, double, double) {
  out_[key] = value;
}
void ParamWriter::integer(const std::string& key, int& value, int, int) {
  out_[key] = static_cast<int64_t>(value);
}
void ParamWriter::boolean(const std::string& key, bool& value) { out_[key] = value; }
void ParamWriter::text(const std::string& key, std::string& value) { out_[key] = value; }
void ParamWriter::choice(const std::string& key, std::string& value,
                         const std::vector<std::string>&) {
  out_[key] = value;
}
void ParamWriter::vector(const std::string& key, std::vector<double>& value, size_t) {
  yaml::node_t seq;
  seq.d = yaml::sequence_t{};
  for (double v : value) seq.asSequence().push_back(yaml::node_t(v));
  out_.asMap()[yaml::node_t(key)] = seq;
}

}  // namespace ins_ndt_fdie
