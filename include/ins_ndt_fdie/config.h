/** @brief Strict YAML parameter loading: unknown keys, wrong types and out-of-range values are
 * errors. */
#pragma once

#include <mrpt/containers/yaml.h>

#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** A configuration error; the message names the file, the key and the expected form. */
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** Reads a YAML file; throws ConfigError naming the file on a missing file or a syntax error. */
mrpt::containers::yaml loadYamlFile(const std::string& path);

/** A copy of `base` with the keys of `overrides` replacing or adding values (maps merge by key). */
mrpt::containers::yaml mergeYamlMaps(const mrpt::containers::yaml& base,
                                     const mrpt::containers::yaml& overrides);

/**
 * Fills a Params struct from a YAML map. Params structs list their fields once, in
 * `template <class V> void visit(V& v)`, with calls such as
 * `v.number("max_range_m", max_range_m, 0.5, 300.0)`; the same list drives loading
 * (ParamLoader) and writing the defaults (ParamWriter), so the two cannot disagree.
 */
class ParamLoader {
 public:
  /** @param context names the source in messages, e.g. "params/gnss_only.yaml". */
  ParamLoader(const mrpt::containers::yaml& node, std::string context);

  void number(const std::string& key, double& value, double min_value, double max_value);
  void integer(const std::string& key, int& value, int min_value, int max_value);
  void boolean(const std::string& key, bool& value);
  void text(const std::string& key, std::string& value);
  /** A string restricted to `allowed`. */
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed);
  /** A list of numbers of a fixed length (e.g. a lever arm [x, y, z]). */
  void vector(const std::string& key, std::vector<double>& value, size_t length);

  /** A nested map of parameters (its own Params struct with a visit()). */
  template <class SubParams>
  void section(const std::string& key, SubParams& sub) {
    consumed_.insert(key);
    if (!node_.has(key)) {
      missing_.push_back(key);
      return;
    }
    ParamLoader child(mrpt::containers::yaml(node_.asMap().at(mrpt::containers::yaml::node_t(key))),
                      context_ + ": " + key);
    sub.visit(child);
    child.finish();
    for (const auto& m : child.missing_) missing_.push_back(key + "." + m);
  }

  /** Throws ConfigError if the map has keys no field consumed. */
  void finish() const;
  /** Keys the params declare that the YAML did not contain (their defaults were kept). */
  const std::vector<std::string>& missingKeys() const { return missing_; }

 private:
  bool fetch(const std::string& key, std::string& scalar_text);
  [[noreturn]] void fail(const std::string& key, const std::string& expected,
                         const std::string& got) const;

  mrpt::containers::yaml node_;
  std::string context_;
  std::set<std::string> consumed_;
  std::vector<std::string> missing_;
};

/** Writes the current values of a Params struct as a YAML map (same visit() list). */
class ParamWriter {
 public:
  void number(const std::string& key, double& value, double, double);
  void integer(const std::string& key, int& value, int, int);
  void boolean(const std::string& key, bool& value);
  void text(const std::string& key, std::string& value);
  void choice(const std::string& key, std::string& value, const std::vector<std::string>&);
  void vector(const std::string& key, std::vector<double>& value, size_t);
  template <class SubParams>
  void section(const std::string& key, SubParams& sub) {
    ParamWriter child;
    sub.visit(child);
    out_.asMap()[mrpt::containers::yaml::node_t(key)] = child.out_.node();
  }
  const mrpt::containers::yaml& yaml() const { return out_; }

 private:
  mrpt::containers::yaml out_ = mrpt::containers::yaml::Map();
};

/** Loads a Params struct from a YAML map, rejecting unknown keys. */
template <class Params>
Params loadParams(const mrpt::containers::yaml& node, const std::string& context) {
  Params p;
  ParamLoader loader(node, context);
  p.visit(loader);
  loader.finish();
  return p;
}

/** The YAML form of a Params struct's values. */
template <class Params>
mrpt::containers::yaml paramsToYaml(Params p) {
  ParamWriter writer;
  p.visit(writer);
  return writer.yaml();
}

}  // namespace ins_ndt_fdie
