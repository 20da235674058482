/** @brief NdtMatcher plugin: each scan preprocessed and registered to a sliding-window map (paper
 * §2.3). */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/pose_timeline.h>

#include "geometric_degeneracy.h"
#include "mapping_fdi.h"
#include "ndt_covariance_model.h"
#include "ndt_scan_csv.h"
#include "scan_analysis.h"
#include "scan_preprocessing.h"
#include "sliding_window_ndt.h"

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <utility>

namespace ins_ndt_fdie {

struct NdtMatcherParams {
  std::string solution_name = "ndt";
  /** nav_state: priors and deskew from NavStateEvents (the INS/GNSS filter);
   *  constant_velocity: LiDAR-only odometry, the prior extrapolated from the registered poses. */
  std::string prior = "nav_state";
  /**
   * [s] With prior constant_velocity: the velocity is that of the last registered poses over at
   * least this long (PoseTimeline::extrapolated). 0 takes the last two poses, whose error
   * alternates from scan to scan and doubles through the extrapolation; a longer baseline
   * averages it out.
   */
  double constant_velocity_baseline_s = 0.5;
  std::string prior_source = "";   ///< NavStateEvent source to follow ("" = any)
  std::string selection = "auto";  ///< auto (paper rule) | pure | idm
  /**
   * With prior nav_state: prior (the prior itself, as the paper) | propagated (the prior's
   * motion since the last scan applied to that scan's registered pose, see initialGuess).
   * propagated starts Newton next to the optimum (fewer iterations) but lets the window drift
   * as odometry does; prior pulls it back toward the INS/GNSS solution wherever the scene
   * leaves a direction weakly constrained.
   */
  std::string initial_guess = "prior";
  /** tf frames: when the data has a static transform base_frame <- lidar_frame (a bag's
   *  /tf_static, the simulator), it replaces the lever arm and boresight below. */
  std::string base_frame = "base_link";
  std::string lidar_frame = "velodyne";
  std::vector<double> lever_arm_body_to_lidar_m = {0.0, 0.0, 1.8};
  std::vector<double> boresight_body_to_lidar_rpy_deg = {0.0, 0.0, 0.0};
  double max_scan_wait_s = 0.5;  ///< [s] a scan waits at most this for priors past its end
  /**
   * [m] With prior nav_state the window starts (its first scan enters at the prior) only once
   * the prior's position standard deviation is at most this on every axis, and its attitude's
   * at most start_max_prior_attitude_std_deg: the window stays anchored to its first scans for
   * as long as it lives (a pitch error there makes every later pose climb). Earlier scans
   * publish the prior, reason prior_uncertain. 0: no check. A NavState without covariance passes.
   */
  double start_max_prior_std_m = 0.5;
  double start_max_prior_attitude_std_deg = 0.3;  ///< [deg] roll, pitch and heading
  /** [m] With prior nav_state, a registered pose this far from the prior restarts the window
   *  at the prior (reason far_from_prior): the gross-failure guard of a window that drifted. */
  double restart_deviation_m = 5.0;
  int max_pending_scans = 20;      ///< more waiting scans: the oldest is dropped (counted)
  bool write_per_scan_csv = true;  ///< ndt_scans_<solution>.csv in the run's output folder
  /**
   * Ground points (selection_rule's ground test) constrain only height, roll and pitch: the
   * beam rings on flat ground, thin lines in the map voxels, otherwise pull each scan back
   * toward the map scans' positions (NDT "sticks" where walls leave the motion unobserved).
   */
  bool ground_height_only = true;
  /**
   * The mapping FDI (paper §2.4.1, Fig. 6) on every registered scan before it enters the
   * window: its height and roll change since the last accepted scan against the prior's change
   * over the same interval; the scan enters the window at the corrected pose (and is published
   * there). Needs prior nav_state.
   */
  bool mapping_fdi = false;
  fdie::MappingFdiParams fdi;
  /** ScanMatch::covariance (the pose against the truth) from the registration covariance. */
  NdtCovarianceParams pose_covariance;
  /** Degenerate translation directions from the matched surfaces' normals, inflated in the
   *  registration covariance (so in ScanMatch::covariance and the relative motions too). */
  GeometricDegeneracyParams geometric_degeneracy;
  ScanPreprocessingParams preprocessing;
  SlidingWindowNdtParams matcher;
  ScanAnalysisParams selection_rule;

  template <class V>
  void visit(V& v);
};

/**
 * Per scan (KISS-ICP style, top to bottom): prior -> deskew -> ROI -> voxel -> select
 * pure/IDM -> align to the window -> update the window -> publish. Scans wait until priors
 * cover their whole sweep (events arrive in stamp order, the sweep's end comes later).
 * Publishes ScanMatchEvent and NavSolution(solution_name) for every scan; a scan whose
 * registration fails publishes its initial guess (flagged not converged) and enters the window
 * at it; a scan registered farther than restart_deviation_m from the prior restarts the window.
 */
class NdtMatcher : public PluginBase {
  DEFINE_MRPT_OBJECT(NdtMatcher, ins_ndt_fdie)

 public:
  void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) override;
  HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;
  const NdtMatcherParams& params() const { return params_; }

 protected:
  void onNavState(const NavStateEvent& e) override;
  void onLidarScan(const LidarScanEvent& e) override;
  void onEndOfData(const EndOfDataEvent& e) override;

 private:
  void processReadyScans(bool flush);
  void processScan(const LidarScan& scan);
  /** Deskew, region of interest and voxel filter (their times into `m`). */
  PointCloudXYZ preprocess(const LidarScan& scan, ScanMatch* m);
  /** Sensor-frame points in the vehicle frame (the selection rule's frame). */
  PointCloudXYZ vehicleFrame(const PointCloudXYZ& points_sensor) const;
  /**
   * The scan's sensor pose: the prior for a window's first scan, else the registration; a
   * registration farther than restart_deviation_m from the prior restarts the window at it.
   */
  Eigen::Isometry3d alignOrRestart(const PointCloudXYZ& points, const Eigen::Isometry3d& prior_body,
                                   ScanMatch* m);
  /** Selection rule and registration; the registered sensor pose, or the guess if it failed. */
  Eigen::Isometry3d registerScan(const PointCloudXYZ& points, const Eigen::Isometry3d& sensor_guess,
                                 const Eigen::Isometry3d* unobserved_from, ScanMatch* m);
  /**
   * With nav_state: the prior moved by the prior's own motion since the last scan from where
   * that scan ended up, T_last_registered T_last_prior^-1 T_prior. The window lives in the frame
   * of its registered poses, which sits off the prior (its first scans' prior error plus drift);
   * the guess carries that offset forward, so Newton starts within the prior's short-term error
   * (mm) of the optimum instead of its absolute error (decimetres).
   */
  Eigen::Isometry3d initialGuess(const Eigen::Isometry3d& prior_body) const;
  std::optional<Eigen::Isometry3d> priorBodyPose(Time t) const;
  /** Whether the window may start: see NdtMatcherParams::start_max_prior_std_m. */
  bool priorSettled() const;
  SensorPoseAt sensorPoseAt() const;
  /** The mapping FDI on the registered body pose; the pose the scan enters the window at. */
  Eigen::Isometry3d applyMappingFdi(const Eigen::Isometry3d& registered_body,
                                    const Eigen::Isometry3d& prior_body, ScanMatch* m);
  /**
   * The geometric degeneracy of the converged registration of `source` at `sensor_pose`
   * against the window's finest map: m->registration_covariance inflated along its degenerate
   * directions, described in m->detail.
   */
  void flagGeometricDegeneracy(const PointCloudXYZ& source, const Eigen::Isometry3d& sensor_pose,
                               ScanMatch* m);
  /** ScanMatch::covariance from the registration's and the distance since the window began. */
  void setPoseCovariance(ScanMatch* m);
  /** The distance travelled since the window's first scan, after a scan entered it. */
  void trackWindow(const ScanMatch& m);
  void publish(const ScanMatch& match);

  /** The string-valued modes of NdtMatcherParams, parsed once in initialize(). */
  enum class PriorMode { kNavState, kConstantVelocity };
  enum class Selection { kAuto, kPure, kIdm };
  enum class InitialGuess { kPrior, kPropagated };

  NdtMatcherParams params_;
  PriorMode prior_mode_ = PriorMode::kNavState;
  Selection selection_ = Selection::kAuto;
  InitialGuess initial_guess_ = InitialGuess::kPrior;
  Eigen::Isometry3d sensor_in_body_ = Eigen::Isometry3d::Identity();
  std::unique_ptr<SlidingWindowNdt> window_;
  PoseTimeline nav_states_{30.0, 0.25};
  PoseTimeline registered_{30.0, 1.0};  ///< body poses of registered scans (odometry prior)
  double prior_position_std_m_ = -1.0;  ///< of the newest NavState; < 0: unknown
  double prior_attitude_std_deg_ = -1.0;
  Matrix6d prior_pose_covariance_ = Matrix6d::Identity() * -1.0;  ///< of the newest NavState
  fdie::MappingFdi fdi_;
  std::map<std::string, size_t> fdi_counts_;  ///< "height.<branch>" / "roll.<branch>"
  double distance_since_anchor_m_ = 0.0;      ///< travelled since the window's first scan
  std::optional<Eigen::Vector3d> last_window_position_;
  size_t covariance_invalid_ = 0;
  size_t scans_geometrically_degenerate_ = 0;  ///< with a degenerate direction (geometry)
  /** Body prior and published body pose of the last scan that entered the window. */
  std::optional<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>> last_prior_and_registered_;
  std::deque<std::shared_ptr<const LidarScan>> pending_;
  std::unique_ptr<NdtScanCsvWriter> csv_;  ///< with write_per_scan_csv and an output folder
  size_t scans_in_ = 0, scans_matched_ = 0, scans_converged_ = 0, scans_idm_ = 0;
  size_t scans_without_prior_ = 0, scans_dropped_ = 0, scans_not_deskewed_ = 0;
  size_t scans_prior_uncertain_ = 0, scans_restarted_ = 0;
  int window_id_ = 0;  ///< incremented when the window restarts (ScanMatch::window_id)
  double last_total_ms_ = 0.0;
  std::string last_reason_;
};

template <class V>
void NdtMatcherParams::visit(V& v) {
  v.text("solution_name", solution_name);
  v.choice("prior", prior, {"nav_state", "constant_velocity"});
  v.number("constant_velocity_baseline_s", constant_velocity_baseline_s, 0.0, 10.0);
  v.text("prior_source", prior_source);
  v.choice("selection", selection, {"auto", "pure", "idm"});
  v.choice("initial_guess", initial_guess, {"propagated", "prior"});
  v.text("base_frame", base_frame);
  v.text("lidar_frame", lidar_frame);
  v.vector("lever_arm_body_to_lidar_m", lever_arm_body_to_lidar_m, 3);
  v.vector("boresight_body_to_lidar_rpy_deg", boresight_body_to_lidar_rpy_deg, 3);
  v.number("max_scan_wait_s", max_scan_wait_s, 0.0, 10.0);
  v.number("start_max_prior_std_m", start_max_prior_std_m, 0.0, 100.0);
  v.number("start_max_prior_attitude_std_deg", start_max_prior_attitude_std_deg, 0.0, 180.0);
  v.number("restart_deviation_m", restart_deviation_m, 0.0, 1000.0);
  v.integer("max_pending_scans", max_pending_scans, 1, 1000);
  v.boolean("write_per_scan_csv", write_per_scan_csv);
  v.boolean("ground_height_only", ground_height_only);
  v.boolean("mapping_fdi", mapping_fdi);
  v.section("fdi", fdi);
  v.section("pose_covariance", pose_covariance);
  v.section("geometric_degeneracy", geometric_degeneracy);
  v.section("preprocessing", preprocessing);
  v.section("matcher", matcher);
  v.section("selection_rule", selection_rule);
}

}  // namespace ins_ndt_fdie
