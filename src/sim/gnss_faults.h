/**
 * @brief Injected GNSS faults of the simulator (`gnss.faults` in a scenario): position jumps,
 * frozen fixes and outages on scheduled windows, applied to the receiver's output only, so the
 * bag and the live source deliver the faulty fixes while reference.csv stays the truth.
 */
#pragma once

#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/types.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/** One scheduled fault, in scenario time (s from the start of the drive). */
struct GnssFaultParams {
  /** jump: the fix moves by (east_m, north_m, up_m); freeze: the fix and velocity repeat the
   *  last value delivered before the window; outage: no fix at all. */
  std::string type = "jump";
  double start_s = 0.0;     ///< [s] scenario time the window opens
  double duration_s = 5.0;  ///< [s] window length, > 0
  double east_m = 0.0;      ///< [m] jump offset (jumps only)
  double north_m = 0.0;     ///< [m]
  double up_m = 0.0;        ///< [m]
  template <class V>
  void visit(V& v) {
    v.choice("type", type, {"jump", "freeze", "outage"});
    v.number("start_s", start_s, 0.0, 1e6);
    v.number("duration_s", duration_s, 1e-3, 1e6);
    v.number("east_m", east_m, -1e4, 1e4);
    v.number("north_m", north_m, -1e4, 1e4);
    v.number("up_m", up_m, -1e4, 1e4);
  }
  bool contains(double scenario_t) const {
    return scenario_t >= start_s && scenario_t < start_s + duration_s;
  }
};

/**
 * Parses the `faults` list of the gnss section strictly: unknown keys and types, a duration
 * <= 0, an offset on a freeze or outage, and overlapping windows are ConfigErrors naming
 * `context`[i] and the key. A null node is no faults.
 */
std::vector<GnssFaultParams> parseGnssFaults(const mrpt::containers::yaml& list,
                                             const std::string& context);

/** What the receiver delivers at one epoch (in and out of applyGnssFaults). */
struct GnssReceiverOutput {
  bool has_fix = false;
  GnssFix fix;
  GnssVelocity velocity;
  Eigen::Vector3d error_enu_m = Eigen::Vector3d::Zero();  ///< measured - true antenna
};

/**
 * Applies a schedule to the receiver's output epoch by epoch (in time order). Holds the last
 * delivered fix for freezes; a freeze with nothing delivered before it delivers no fix.
 */
class GnssFaultInjector {
 public:
  GnssFaultInjector(std::vector<GnssFaultParams> faults, Datum datum);

  /** Returns the fault acting at scenario_t (nullptr: none) after applying it to `out`. */
  const GnssFaultParams* apply(double scenario_t, const Eigen::Vector3d& true_antenna_enu_m,
                               GnssReceiverOutput& out);
  const std::vector<GnssFaultParams>& faults() const { return faults_; }

 private:
  std::vector<GnssFaultParams> faults_;
  Datum datum_;
  std::optional<GnssReceiverOutput> last_delivered_;
  Eigen::Vector3d last_measured_enu_m_ = Eigen::Vector3d::Zero();
};

/** Writes start_s,end_s,type,east_m,north_m,up_m (UTC seconds) of the faults. Throws on I/O. */
void writeGnssFaultsCsv(const std::string& path, const std::vector<GnssFaultParams>& faults,
                        double start_time_s);

}  // namespace ins_ndt_fdie::sim
