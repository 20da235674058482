/** @brief Minimal argument parsing for the ins_ndt_fdie subcommands (--key value, repeatable keys).
 */
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ins_ndt_fdie::apps {

/** A usage error: the program prints it with the subcommand's usage and exits with code 2. */
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * Parses `--key value` pairs and `--flag` switches. Every key must be declared; unknown
 * keys, missing values and missing required keys throw UsageError naming the key.
 */
class CommandLine {
 public:
  CommandLine(std::string command, std::string usage);
  CommandLine& option(const std::string& key, bool required, bool repeatable = false);
  CommandLine& flag(const std::string& key);
  void parse(const std::vector<std::string>& args);

  bool has(const std::string& key) const;
  std::string get(const std::string& key) const;  ///< throws UsageError if absent
  std::string getOr(const std::string& key, const std::string& fallback) const;
  std::vector<std::string> getAll(const std::string& key) const;
  double getNumber(const std::string& key, double fallback) const;
  const std::string& usage() const { return usage_; }

 private:
  struct Spec {
    bool required = false, repeatable = false, is_flag = false;
  };
  std::string command_, usage_;
  std::map<std::string, Spec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
};

/**
 * Runs a subcommand body with the conventions all subcommands share: --help / -h prints the
 * usage (exit 0), a UsageError prints the message and the usage (exit 2), any other error
 * prints "ins_ndt_fdie COMMAND: message" (exit 1); otherwise the body's exit code.
 */
int runSubcommand(const std::string& command, const std::string& usage,
                  const std::vector<std::string>& args, const std::function<int()>& body);

/** Subcommand entry points; each returns the process exit code. */
int runCommand(const std::vector<std::string>& args);
int evalCommand(const std::vector<std::string>& args);
int paramsCommand(const std::vector<std::string>& args);
int benchCommand(const std::vector<std::string>& args);
int simCommand(const std::vector<std::string>& args);
int injectCommand(const std::vector<std::string>& args);

}  // namespace ins_ndt_fdie::apps
