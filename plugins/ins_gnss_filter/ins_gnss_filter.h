/** @brief InsGnssFilter plugin: the 21-state INS/GNSS EKF (paper §2.1) on the plugin kernel. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>

#include "gnss_lockout_tracker.h"
#include "ins_gnss_core.h"

#include <fstream>
#include <map>
#include <memory>
#include <optional>

namespace ins_ndt_fdie {

struct InsGnssFilterParams {
  std::string solution_name = "ins_gnss_fi";  ///< forward (real-time) solution
  std::string rts_solution_name = "";         ///< non-empty: RTS-smoothed solution at the end
  double solution_rate_hz = 10.0;             ///< [Hz] NavSolution output rate
  double nav_state_rate_hz = 50.0;            ///< [Hz] NavStateEvent (prior) rate, 0 = every IMU
  /** Reference CSV whose first epoch is the whole initial state (paper: "reliable reference for
   *  the first epoch"); relative to the pipeline file. "" = align from GNSS. */
  std::string initial_state_from_reference = "";
  bool fuse_lidar_pose = false;  ///< ScanMatch poses fed back as measurements (beyond the paper)
  std::string lidar_pose_source = "";     ///< ScanMatchEvent source to fuse ("" = any)
  double lidar_pose_min_sigma_m = 0.05;   ///< [m] floor of the fused position sigma
  double lidar_pose_min_sigma_deg = 0.1;  ///< [deg] floor of the fused attitude sigma
  /**
   * LiDAR-aided EKF: the ScanMatchEvents of this source (the FDIE arbitrator's accepted
   * registrations; "" = off) are fused as the relative motion between consecutive ones, the
   * pose at every LiDAR scan's start being cloned for it (stochastic cloning: exact however
   * late the registration arrives). The pipeline must connect that plugin to this one
   * (`observes`).
   */
  std::string lidar_motion_source = "";
  /** [s] Consecutive accepted registrations farther apart are not fused (the later one starts
   *  a new pair): the window no longer holds the earlier scan. */
  double lidar_motion_max_interval_s = 0.5;
  double lidar_motion_covariance_scale = 1.0;  ///< multiplies the registration covariance
  double lidar_motion_min_sigma_m = 0.005;   ///< [m] added in quadrature to each translation sigma
  double lidar_motion_min_sigma_deg = 0.02;  ///< [deg] added in quadrature to each rotation sigma
  /**
   * "all": GNSS fixes and velocities are fused throughout. "alignment_only": the GNSS-excluded
   * sub-filter of the integrity monitor (IMU, vehicle constraints and speed, LiDAR motions):
   * GNSS is fused only from the start until gnss_excluded_after_alignment_s after the
   * alignment (an INS cannot align its heading without it, and a heading left at the
   * alignment's few degrees would turn every metre driven into centimetres of drift), never
   * afterwards (counted), and the solution is published only from then on: before, it is not
   * free of GNSS.
   */
  std::string gnss_fusion = "all";
  double gnss_excluded_after_alignment_s = 30.0;  ///< [s] see gnss_fusion
  bool write_decisions_csv = true;  ///< fault_isolation_<solution>.csv in the output folder
  /** tf frames: a static transform imu_frame <- gnss_frame in the data replaces the filter's
   *  lever_arm_imu_to_gnss_m. */
  std::string imu_frame = "base_link";
  std::string gnss_frame = "gnss_link";
  ins::InsGnssParams filter;

  template <class V>
  void visit(V& v) {
    v.text("solution_name", solution_name);
    v.text("rts_solution_name", rts_solution_name);
    v.number("solution_rate_hz", solution_rate_hz, 0.1, 1000.0);
    v.number("nav_state_rate_hz", nav_state_rate_hz, 0.0, 1000.0);
    v.text("initial_state_from_reference", initial_state_from_reference);
    v.boolean("fuse_lidar_pose", fuse_lidar_pose);
    v.text("lidar_pose_source", lidar_pose_source);
    v.number("lidar_pose_min_sigma_m", lidar_pose_min_sigma_m, 0.0, 100.0);
    v.number("lidar_pose_min_sigma_deg", lidar_pose_min_sigma_deg, 0.0, 90.0);
    v.text("lidar_motion_source", lidar_motion_source);
    v.number("lidar_motion_max_interval_s", lidar_motion_max_interval_s, 0.01, 60.0);
    v.number("lidar_motion_covariance_scale", lidar_motion_covariance_scale, 1e-6, 1e6);
    v.number("lidar_motion_min_sigma_m", lidar_motion_min_sigma_m, 0.0, 100.0);
    v.number("lidar_motion_min_sigma_deg", lidar_motion_min_sigma_deg, 0.0, 90.0);
    v.choice("gnss_fusion", gnss_fusion, {"all", "alignment_only"});
    v.number("gnss_excluded_after_alignment_s", gnss_excluded_after_alignment_s, 0.0, 1e6);
    v.boolean("write_decisions_csv", write_decisions_csv);
    v.text("imu_frame", imu_frame);
    v.text("gnss_frame", gnss_frame);
    v.section("filter", filter);
  }
};

/**
 * Feeds IMU, GNSS, vehicle speed (and optionally LiDAR poses) to InsGnssCore; publishes
 * NavStateEvent priors (for deskew and NDT) and NavSolution epochs; at the end of data the
 * RTS-smoothed solution. Every fault-isolation decision is written to a CSV; GNSS lock-outs
 * (gnss_lockout_tracker.h) are published as GnssLockoutEvents.
 */
class InsGnssFilter : public PluginBase {
  DEFINE_MRPT_OBJECT(InsGnssFilter, ins_ndt_fdie)

 public:
  void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) override;
  HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;
  /** The filter's state at any time of the processed span (deskew, priors). */
  std::optional<NavState> stateAt(Time t) const;
  const ins::InsGnssCore& core() const { return *core_; }

 protected:
  void onImu(const ImuEvent& e) override;
  void onGnssFix(const GnssFixEvent& e) override;
  void onGnssVelocity(const GnssVelocityEvent& e) override;
  void onWheelSpeed(const WheelSpeedEvent& e) override;
  void onLidarScan(const LidarScanEvent& e) override;
  void onScanMatch(const ScanMatchEvent& e) override;
  void onEndOfData(const EndOfDataEvent& e) override;

 private:
  void ensureDatum(const Geodetic& candidate);
  void initializeFromReferenceFile(const std::string& path);
  void publishOutputs(Time t);
  void writeDecisions();
  void publishSmoothed();
  /** gnss_fusion alignment_only and the alignment long enough ago: GNSS is not fused. */
  bool gnssExcluded() const;
  /** The relative motion from the last accepted registration to `match`, if they pair up. */
  void fuseLidarMotion(const ScanMatch& match);

  InsGnssFilterParams params_;
  Datum datum_;
  std::unique_ptr<ins::InsGnssCore> core_;
  std::unique_ptr<std::ofstream> decisions_csv_;
  Time last_nav_state_t_ = -1e300, last_solution_t_ = -1e300;
  size_t solutions_published_ = 0, lidar_poses_fused_ = 0;
  std::optional<ScanMatch> lidar_motion_anchor_;      ///< the last accepted registration
  std::map<std::string, size_t> lidar_motion_skips_;  ///< by reason
  std::optional<ins::GnssLockoutTracker> lockouts_;   ///< from the GNSS position decisions
  std::optional<Time> aligned_t_;                     ///< the first epoch after the alignment
  Time last_imu_t_ = -1e300;
  size_t gnss_not_fused_ = 0;  ///< fixes and velocities gnss_fusion excluded
};

}  // namespace ins_ndt_fdie
