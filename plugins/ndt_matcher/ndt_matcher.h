/** @brief NdtMatcher plugin: each scan preprocessed and registered to a sliding-window map (paper §2.3). */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/pose_timeline.h>

#include "scan_analysis.h"
#include "scan_preprocessing.h"
#include "sliding_window_ndt.h"

#include <deque>
#include <fstream>
#include <memory>
#include <optional>

namespace ins_ndt_fdie {

struct NdtMatcherParams {
  std::string solution_name = "ndt";
  /** nav_state: priors and deskew from NavStateEvents (the INS/GNSS filter);
   *  constant_velocity: LiDAR-only odometry from the last two registered poses. */
  std::string prior = "nav_state";
  std::string prior_source = "";       ///< NavStateEvent source to follow ("" = any)
  std::string selection = "auto";      ///< auto (paper rule) | pure | idm
  /** tf frames: when the data has a static transform base_frame <- lidar_frame (a bag's
   *  /tf_static, the simulator), it replaces the lever arm and boresight below. */
  std::string base_frame = "base_link";
  std::string lidar_frame = "velodyne";
  std::vector<double> lever_arm_body_to_lidar_m = {0.0, 0.0, 1.8};
  std::vector<double> boresight_body_to_lidar_rpy_deg = {0.0, 0.0, 0.0};
  double max_scan_wait_s = 0.5;        ///< [s] a scan waits at most this for priors past its end
  int max_pending_scans = 20;          ///< more waiting scans: the oldest is dropped (counted)
  bool write_per_scan_csv = true;      ///< ndt_scans_<solution>.csv in the run's output folder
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
 * registration fails publishes the prior (flagged not converged) and enters the window at it.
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
  std::optional<Eigen::Isometry3d> priorBodyPose(Time t) const;
  SensorPoseAt sensorPoseAt() const;
  void publish(const ScanMatch& match);
  void writeCsvRow(const ScanMatch& match);

  NdtMatcherParams params_;
  Eigen::Isometry3d sensor_in_body_ = Eigen::Isometry3d::Identity();
  std::unique_ptr<SlidingWindowNdt> window_;
  PoseTimeline nav_states_{30.0, 0.25};
  PoseTimeline registered_{30.0, 1.0};  ///< body poses of registered scans (odometry prior)
  std::deque<std::shared_ptr<const LidarScan>> pending_;
  std::unique_ptr<std::ofstream> csv_;
  size_t scans_in_ = 0, scans_matched_ = 0, scans_converged_ = 0, scans_idm_ = 0;
  size_t scans_without_prior_ = 0, scans_dropped_ = 0, scans_not_deskewed_ = 0;
  double last_total_ms_ = 0.0;
  std::string last_reason_;
};

template <class V>
void NdtMatcherParams::visit(V& v) {
  v.text("solution_name", solution_name);
  v.choice("prior", prior, {"nav_state", "constant_velocity"});
  v.text("prior_source", prior_source);
  v.choice("selection", selection, {"auto", "pure", "idm"});
  v.text("base_frame", base_frame);
  v.text("lidar_frame", lidar_frame);
  v.vector("lever_arm_body_to_lidar_m", lever_arm_body_to_lidar_m, 3);
  v.vector("boresight_body_to_lidar_rpy_deg", boresight_body_to_lidar_rpy_deg, 3);
  v.number("max_scan_wait_s", max_scan_wait_s, 0.0, 10.0);
  v.integer("max_pending_scans", max_pending_scans, 1, 1000);
  v.boolean("write_per_scan_csv", write_per_scan_csv);
  v.section("preprocessing", preprocessing);
  v.section("matcher", matcher);
  v.section("selection_rule", selection_rule);
}

}  // namespace ins_ndt_fdie
