/** @brief ROS-free INS/GNSS filter core: strapdown, 21(+1)-state error-state EKF, updates. */
#pragma once

#include "error_state_ekf.h"
#include "frame_boundary.h"
#include "imu_flat_top_detector.h"
#include "initial_alignment.h"
#include "measurement_latency.h"
#include "relative_pose_model.h"
#include "ins_gnss_params.h"
#include "rts_smoother.h"
#include "stationarity_detector.h"

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie::ins {

/** Counted (never silent) input problems and filter events. */
struct FilterCounters {
  long imu_samples = 0;
  long imu_nonfinite_skipped = 0;
  long imu_backwards_skipped = 0;  ///< stamp earlier than or equal to the previous one
  long imu_saturated_skipped = 0;  ///< a flat top (imu_saturation_min_duration_s)
  long imu_gaps = 0;               ///< step longer than imu_max_gap_s (propagated anyway)
  long fixes_received = 0;
  long fixes_without_status_ignored = 0;
  long fixes_nonfinite_skipped = 0;
  long fixes_default_covariance = 0;         ///< covariance unknown: the parameter was used
  long gnss_velocities_horizontal_only = 0;  ///< no up component (gnss_velocity_vertical)
  long velocities_nonfinite_skipped = 0;
  long speeds_nonfinite_skipped = 0;
  long poses_invalid_skipped = 0;
  long pose_clones = 0;               ///< past poses cloned for relative measurements
  long pose_clones_late_skipped = 0;  ///< requested for a time the filter had passed
  long pose_clones_dropped = 0;       ///< beyond max_pose_clones (the oldest)
  long lidar_motions_fused = 0;
  long lidar_motions_rejected = 0;       ///< by the chi² gate
  long lidar_motions_without_clone = 0;  ///< a pose of the pair was never cloned (or dropped)
  long measurements_before_initialization = 0;  ///< pose / speed before alignment: not used
  long measurements_too_old_dropped = 0;
  long updates_accepted = 0;
  long updates_rejected = 0;
  long lockout_readmissions = 0;
  long divergences = 0;
  long reinitializations = 0;
  long decisions_dropped = 0;  ///< beyond max_decision_records
};

/** The IMU gaps met so far (steps longer than imu_max_gap_s). */
struct ImuGapSummary {
  double longest_s = 0.0;
  Time longest_at_t = 0.0;        ///< the end of the longest gap
  Time from_t = 0.0, to_t = 0.0;  ///< the latest gap (its noise is added while integrating it)
};

struct DivergenceReport {
  Time t = 0.0;
  std::string reason;      ///< "nonfinite_state" or "covariance_not_positive_definite"
  bool recovered = false;  ///< true: restarted from the last healthy state
};

/** A measurement waiting for the IMU to reach its time stamp. */
struct PendingMeasurement {
  enum class Type { kGnssFix, kGnssVelocity, kVehicleSpeed, kPose, kPoseClone };
  Type type = Type::kGnssFix;
  Time t = 0.0;
  GnssFix fix;
  GnssVelocity velocity;
  WheelSpeed speed;
  Eigen::Vector3d pose_position_enu_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond pose_q_enu_from_flu = Eigen::Quaterniond::Identity();
  Eigen::Matrix<double, 6, 6> pose_covariance_map = Eigen::Matrix<double, 6, 6>::Identity();
};

/** Compact nominal state for stateAt(t) (88 bytes per IMU sample). */
struct StateHistoryRecord {
  Time t = 0.0;
  double latitude_rad = 0.0, longitude_rad = 0.0, height_m = 0.0;
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ned_from_frd = Eigen::Quaterniond::Identity();
};

/**
 * The filter without ROS or MRPT: feed it IMU samples, GNSS fixes and velocities, vehicle speed
 * and poses in time order; it aligns itself (or starts from a reference state), runs the
 * strapdown at IMU rate, applies GNSS / ZUPT / ZIHR / NHC / speed / pose updates with chi²
 * fault isolation, counts every bad input, recovers from divergence, keeps a state history for
 * stateAt(t) and (optionally) the forward pass for the RTS smoother. Measurements ahead of the
 * IMU wait for it and are applied exactly at their stamp; late ones (up to
 * max_measurement_latency_s) use the nominal state at their stamp for the innovation.
 */
class InsGnssCore {
 public:
  explicit InsGnssCore(const InsGnssParams& params);
  ~InsGnssCore();

  /** The map datum; without one, the first accepted fix becomes the datum. */
  void setDatum(const Geodetic& origin);
  bool hasDatum() const { return map_frame_ != nullptr; }
  const Geodetic& datum() const { return datum_; }

  /**
   * initial_state_from_reference: the whole initial state, e.g. the reference's first epoch
   * (needs a datum; propagation starts with the next IMU sample after nav.t). Uses
   * nav.covariance when its diagonal is known, else the initial_* sigmas of the params.
   */
  void initializeFromReference(const NavState& nav);

  void processImu(const ImuSample& sample);
  void processGnssFix(const GnssFix& fix);
  void processGnssVelocity(const GnssVelocity& velocity);
  void processWheelSpeed(const WheelSpeed& speed);
  /** LiDAR (or any) pose of the body frame in the map frame; covariance [position; rotation]
   *  in map axes, rotation as a left (map-frame) small angle. Applied when the IMU reaches t. */
  void fusePose(Time t, const Eigen::Vector3d& position_enu_m,
                const Eigen::Quaterniond& q_enu_from_flu,
                const Eigen::Matrix<double, 6, 6>& covariance_map);

  /**
   * Clones the pose at t (the start of a LiDAR scan) when the IMU reaches t, so that a later
   * relative measurement involving t can be fused exactly (see PoseClones). A t the filter has
   * already passed is skipped (counted).
   */
  void requestPoseClone(Time t);
  /**
   * The relative pose of the body from t_from to t_to (both cloned), e.g. an accepted LiDAR
   * registration of the scan at t_to against a window holding the scan at t_from. Fused now,
   * whatever the filter's time: the clones carry the correlation with the current state.
   * Clones older than t_to are dropped afterwards. Returns the decision (none when a clone is
   * missing: counted).
   */
  std::optional<UpdateDecision> fuseLidarMotion(Time t_from, Time t_to,
                                                const RelativePose& measured);

  bool isInitialized() const { return initialized_; }
  std::optional<NavState> navState() const;
  /** Interpolated from the state history (position/velocity linear, attitude slerp). */
  std::optional<NavState> stateAt(Time t) const;
  std::optional<InsState> insStateAt(Time t) const;
  const InsState& insState() const { return state_; }
  const CovarianceMatrix& covariance() const { return ekf_.covariance(); }
  bool isStationary() const;

  const FilterCounters& counters() const { return counters_; }
  const ImuGapSummary& imuGaps() const { return imu_gaps_; }
  const std::vector<UpdateDecision>& decisions() const { return decisions_; }
  std::vector<UpdateDecision> takeDecisions();
  /** The latencies in use (configured, or estimated online: *_latency "estimate"). */
  double gnssVelocityLatency_s() const;
  double vehicleSpeedLatency_s() const;
  const ForwardPassStore& forwardPass() const { return forward_pass_; }
  /** RTS over the stored forward pass (store_forward_pass must be on). */
  std::vector<SmoothedEpoch> smooth() const { return smoothRts(forward_pass_.epochs()); }

  /** Called on every detected divergence (after the recovery attempt). */
  void setDivergenceHook(std::function<void(const DivergenceReport&)> hook);
  /** Direct access for tests of the divergence handling. */
  InsState& nominalStateForTesting() { return state_; }

 private:
  using Pending = PendingMeasurement;

  // IMU path (ins_gnss_core.cpp).
  bool acceptImuSample(const ImuSample& sample);
  void integrateTo(Time t_target);
  void recordImuGap(Time from_t, Time to_t);
  /** Adds the gap noise (imu_gap_* densities) for the part of [a, b] inside the latest gap. */
  void addImuGapNoise(Time a, Time b);
  void flushCovariance();
  void checkDivergence();
  void handleDivergence(const std::string& reason);
  void recordHistory();
  void startFilter(const InsState& state, const CovarianceMatrix& covariance);

  // Measurements (ins_gnss_core_updates.cpp).
  void queue(Pending pending);
  void applyDueMeasurements(Time up_to);
  void applyMeasurement(const Pending& pending);
  /** Clones the current pose (the IMU is at the requested time; P flushed). */
  void addPoseClone();
  /** noise_scale: the adaptive scale already applied to m's R (recorded in the decision). */
  UpdateDecision fuse(const Measurement& m, Time t, bool gate_this_kind, double noise_scale = 1.0);
  /** Runs `update` (an EKF update, gated or not) with the bookkeeping of every update: the
   *  decision record, counters, the forward pass for RTS and the divergence checks. */
  UpdateDecision fuseWith(bool gated, const std::function<UpdateDecision(bool gated)>& update);
  /** fuse() with R scaled by the estimator (gnss_noise_scale_adaptive), which then learns
   *  from this epoch unless the gate re-admitted it after a lock-out or the vehicle stands. */
  void fuseWithNoiseScale(Measurement m, Time t, bool gate_this_kind,
                          NoiseScaleEstimator& estimator);
  /** The scale for m's R: the estimator's, from the epochs before this one, or while it has
   *  fewer than min_epochs and gnss_noise_scale_bootstrap is own_epoch, with m's own. */
  double noiseScaleFor(const NoiseScaleEstimator& estimator, const Measurement& m,
                       const Measurement::Noise& predicted_hpht) const;
  /** The LiDAR motion noise scale learns from one relative motion (`predicted`: its prior
   *  covariance H P_cc H^T), under the rule of lidar_motion_noise_scale.learn_from. */
  void learnLidarMotionNoiseScale(const CloneMeasurement& m, const Eigen::MatrixXd& predicted,
                                  const UpdateDecision& decision);
  void constraintUpdates();
  /** ZIHR once zihr_update_interval_s of stationary samples are collected. */
  void zihrUpdate();
  /** A fix as one 3-D update or as horizontal then vertical (gnss_position_test), with the
   *  noise scales of its fix status. */
  void fuseGnssPosition(const Measurement& m, Time t, GnssFixStatus status);
  /** The levelled mean specific force of the stationarity window has a horizontal part. */
  bool accelerating() const;
  /** [m/s²] along the vehicle's forward axis: the IMU's mean specific force over the
   *  stationarity window plus gravity, in the attitude of `s`. */
  double forwardAcceleration_mps2(const InsState& s) const;
  /** The GNSS velocity carried to its stamp (gnss_velocity_latency*), NED; the online latency
   *  estimate learns from the measured value first. */
  Eigen::Vector3d gnssVelocityAtStamp(Time t, const Eigen::Vector3d& measured_ned);
  /** The vehicle speed carried to its stamp (vehicle_speed_latency*) in the state `at`. */
  double vehicleSpeedAtStamp(Time t, double measured_mps, const InsState& at);
  bool gnssPositionCovariance(const GnssFix& fix, Eigen::Matrix3d& covariance_ned) const;
  /** With gnss_correlated_error_fraction > 0: that share of the fix's variance becomes the
   *  correlated error state's steady-state variance; returns the white rest (the fix's R). */
  Eigen::Matrix3d splitCorrelatedGnssError(const Eigen::Matrix3d& covariance_ned,
                                           GnssFixStatus status);
  /** The learnt variance scales of a fix of this status per NED axis (1 when not adaptive). */
  Eigen::Vector3d gnssPositionNoiseScales(GnssFixStatus status) const;
  static size_t gnssStatusClass(GnssFixStatus status);
  Eigen::Matrix3d gnssVelocityCovariance(const GnssVelocity& velocity) const;
  void tryAlignment();
  void recordDecision(const UpdateDecision& decision);

  InsGnssParams params_;
  ProcessNoise noise_;
  ErrorStateEkf ekf_;
  StationarityDetector stationarity_;
  VehicleMounting mounting_;
  Eigen::Vector3d lever_arm_imu_to_gnss_frd_m_;
  Geodetic datum_;
  std::unique_ptr<MapFrame> map_frame_;

  bool initialized_ = false;
  InsState state_;
  InsState last_healthy_state_;
  bool has_healthy_state_ = false;
  bool have_imu_ = false;
  ImuSampleInterpolator imu_samples_;  ///< the last three accepted IMU samples (raw, FRD)
  ImuFlatTopDetector imu_flat_tops_;
  Time last_imu_t_ = 0.0;    ///< stamp of the latest accepted sample
  ImuRatesFrd current_raw_;  ///< raw rates at state_.t (interpolated)

  /** The GNSS position noise scales, one set per fix status: a receiver (or its driver) reports
   *  a nominal error per fix type times the DOP (nmea_navsat_driver: 0.1 m for DGPS, 4 m for
   *  a single-point fix), so its overconfidence differs by a factor of ~1000 in variance
   *  between fix types. One common scale learnt from a mix of both would be neither: fixes of
   *  the weaker type, consistent at scale 1, pull the median NIS down and collapse the scale
   *  of the overconfident type to 1 (UrbanNav HK, 538 s: DGPS fixes fused with 6 cm sigma). */
  struct PositionNoiseScales {
    explicit PositionNoiseScales(const NoiseScaleParams& p)
        : joint(p), horizontal(p), vertical(p) {}
    NoiseScaleEstimator joint, horizontal, vertical;
  };
  static constexpr int kFixStatusClasses = 5;  ///< GnssFixStatus kSingle .. kRtkFixed
  std::vector<PositionNoiseScales> gnss_position_noise_scales_;
  NoiseScaleEstimator gnss_velocity_noise_scale_;
  NoiseScaleEstimator lidar_motion_noise_scale_;
  std::deque<Pending> pending_;
  PropagatedVelocityTrack propagated_velocity_;  ///< for the measurement latencies
  LatencyEstimator gnss_velocity_latency_;
  LatencyEstimator vehicle_speed_latency_;
  std::optional<GnssFix> alignment_fix_;
  std::optional<GnssFix> alignment_previous_fix_;
  std::optional<GnssVelocity> alignment_velocity_;
  std::optional<RollPitch> static_leveling_;

  Time last_full_covariance_check_t_ = -1e300;
  Time last_nhc_t_ = -1e300, last_zupt_t_ = -1e300, last_speed_update_t_ = -1e300;
  bool was_stationary_ = false;
  StationaryRateMean zihr_rates_;  ///< raw gyro samples since the stop or the last ZIHR

  std::deque<StateHistoryRecord> history_;
  ForwardPassStore forward_pass_;
  FilterCounters counters_;
  ImuGapSummary imu_gaps_;
  std::vector<UpdateDecision> decisions_;
  std::function<void(const DivergenceReport&)> divergence_hook_;
};

}  // namespace ins_ndt_fdie::ins
