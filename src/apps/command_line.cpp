/** @brief CommandLine: declared --key value options, strict parsing. */
#include "command_line.h"

#include <cstdlib>
#include <iostream>

namespace ins_ndt_fdie::apps {

CommandLine::CommandLine(std::string command, std::string usage)
    : command_(std::move(command)), usage_(std::move(usage)) {}

CommandLine& CommandLine::option(const std::string& key, bool required, bool repeatable) {
  specs_[key] = Spec{required, repeatable, false};
  return *this;
}

CommandLine& CommandLine::flag(const std::string& key) {
  specs_[key] = Spec{false, false, true};
  return *this;
}

void CommandLine::parse(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--", 0) != 0) throw UsageError(command_ + ": unexpected argument '" + arg + "'");
    const std::string key = arg.substr(2);
    auto spec = specs_.find(key);
    if (spec == specs_.end()) throw UsageError(command_ + ": unknown option '" + arg + "'");
    if (spec->second.is_flag) {
      values_[key].push_back("true");
      continue;
    }
    if (i + 1 >= args.size()) throw UsageError(command_ + ": option '" + arg + "' needs a value");
    if (!spec->second.repeatable && values_.count(key))
      throw UsageError(command_ + ": option '" + arg + "' given twice");
    values_[key].push_back(args[++i]);
  }
  for (const auto& [key, spec] : specs_)
    if (spec.required && !values_.count(key))
      throw UsageError(command_ + ": option '--" + key + "' is required");
}

bool CommandLine::has(const std::string& key) const { return values_.count(key) > 0; }

std::string CommandLine::get(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw UsageError(command_ + ": option '--" + key + "' is required");
  return it->second.front();
}

std::string CommandLine::getOr(const std::string& key, const std::string& fallback) const {
  return has(key) ? get(key) : fallback;
}

std::vector<std::string> CommandLine::getAll(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

double CommandLine::getNumber(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const std::string text = get(key);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
    throw UsageError(command_ + ": option '--" + key + "' needs a number, got '" + text + "'");
  return v;
}

int runSubcommand(const std::string& command, const std::string& usage,
                  const std::vector<std::string>& args, const std::function<int()>& body) {
  try {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      std::cout << usage;
      return 0;
    }
    return body();
  } catch (const UsageError& e) {
    std::cerr << e.what() << "\n" << usage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ins_ndt_fdie " << command << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ins_ndt_fdie::apps
