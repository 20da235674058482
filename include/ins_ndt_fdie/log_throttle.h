/** @brief When a repeated warning is worth a log line: the 1st, 10th, 100th, ... time. */
#pragma once

#include <cstddef>

namespace ins_ndt_fdie {

/** True for 1, 10, 100, ...: a counted problem is logged at those counts only. */
inline bool isPowerOfTen(std::size_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}

}  // namespace ins_ndt_fdie
