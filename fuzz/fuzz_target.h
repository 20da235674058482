/**
 * @brief One macro for a fuzz harness: a libFuzzer entry point in a fuzzing build, an entry of
 * the corpus-replay registry (test_fuzz_corpus) in the normal build.
 *
 * A harness feeds the bytes to one reader or parser and returns 0. The errors that reader
 * documents (std::runtime_error and its subclasses: ConfigError, rosbag and MRPT format errors
 * converted by the readers) are caught by the harness; anything else — a crash, a sanitizer
 * report, another exception, a hang — is a finding.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

namespace ins_ndt_fdie::fuzz {

using FuzzFunction = int (*)(const uint8_t* data, size_t size);

/** Harness name -> function, filled by the static registrations of the replay build. */
inline std::map<std::string, FuzzFunction>& registry() {
  static std::map<std::string, FuzzFunction> functions;
  return functions;
}

struct Registration {
  Registration(const char* name, FuzzFunction function) { registry()[name] = function; }
};

}  // namespace ins_ndt_fdie::fuzz

#ifdef INS_NDT_FDIE_LIBFUZZER
#define INS_NDT_FDIE_FUZZ_TARGET(name)                                      \
  static int fuzzOne_##name(const uint8_t* data, size_t size);              \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    return fuzzOne_##name(data, size);                                      \
  }                                                                         \
  static int fuzzOne_##name(const uint8_t* data, size_t size)
#else
#define INS_NDT_FDIE_FUZZ_TARGET(name)                                                        \
  static int fuzzOne_##name(const uint8_t* data, size_t size);                                \
  static const ::ins_ndt_fdie::fuzz::Registration registration_##name(#name, fuzzOne_##name); \
  static int fuzzOne_##name(const uint8_t* data, size_t size)
#endif
