/**
 * @brief Sensor faults written into a copy of a bag (`ins_ndt_fdie inject`), so that recorded
 * and simulated drives get the same faults: GNSS jumps, frozen values and outages, IMU gaps and
 * saturation, LiDAR dropouts, a half-blocked LiDAR (a truck beside the car), a scan of NaN,
 * clock jumps, duplicated and reordered messages, foreign and corrupt messages, truncation.
 */
#pragma once

#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** One fault: what, on which topic, when (from the bag's first message) and how strong. */
struct BagFault {
  std::string kind;         ///< see faultKinds()
  std::string topic;        ///< "" = the kind's default topic (the simulator's topic names)
  double start_s = 5.0;     ///< [s] after the bag's first message
  double duration_s = 1.0;  ///< [s]; one-message faults act on the first message at start_s
  double magnitude = 0.0;   ///< meaning per kind (m, s, m/s^2, fraction); 0 = the kind's default
};

/** Kind -> one-line description (the --help text of `inject`). */
const std::vector<std::pair<std::string, std::string>>& faultKinds();

/**
 * Parses "KIND[:key=value,...]" with keys topic, start, duration, magnitude; throws
 * std::invalid_argument naming the problem. The defaults of the kind fill the rest.
 */
BagFault parseBagFault(const std::string& spec);

/** True for the kinds that act on one message (the first at start_s), not on a window. */
bool actsOnOneMessage(const std::string& kind);

/** What a fault injection did. */
struct InjectionReport {
  size_t messages_read = 0;
  size_t messages_written = 0;
  size_t messages_changed = 0;  ///< modified, restamped, duplicated or added
  size_t messages_dropped = 0;
  size_t bytes_cut = 0;  ///< truncation
};

/** Copies `in` to `out` with the faults applied; throws std::runtime_error on a bad bag. */
InjectionReport injectBagFaults(const std::string& in, const std::string& out,
                                const std::vector<BagFault>& faults);

}  // namespace ins_ndt_fdie
