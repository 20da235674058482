/** @brief Parameters of the INS/GNSS filter core (units in the names; one visit() list). */
#pragma once

#include "error_dynamics.h"
#include "error_state_ekf.h"
#include <ins_ndt_fdie/imu_grades.h>
#include "measurement_latency.h"
#include "noise_scale_estimator.h"
#include "stationarity_detector.h"

#include <string>
#include <vector>

namespace ins_ndt_fdie::ins {

/**
 * Everything the ROS-free filter core needs. Vectors given in the ROS convention (body FLU,
 * tf-style mounting angles); the core converts them to FRD once (frame_boundary.h).
 * `imu_grade`: "tactical" (paper Table 2) or "consumer" take the preset of imu_grades.h and
 * ignore the custom_* figures; "custom" uses them.
 */
struct InsGnssParams {
  // IMU error model.
  std::string imu_grade = "tactical";
  std::string sensor_error_process = "gauss_markov";  ///< or random_walk (same Q, no decay)
  ImuGrade custom = tacticalGradePwrPak7();

  // Propagation.
  double covariance_propagation_interval_s = 0.05;  ///< Phi accumulated over this span
  double imu_max_gap_s = 0.05;                      ///< larger steps: propagated, counted
  double imu_max_step_s = 0.02;                     ///< long gaps split into such steps
  std::string imu_rate_interpolation = "linear";    ///< or quadratic (strapdown.h)
  /** IMU gaps (no sample for longer than imu_max_gap_s): the strapdown bridges them with the
   *  rates interpolated across, which knows nothing of the motion in between, so the
   *  covariance grows there as for a vehicle of unknown acceleration and turn rate (random
   *  walks of these densities; the IMU's own noise is far smaller). */
  double imu_gap_velocity_noise_mps_per_sqrt_s = 1.0;
  double imu_gap_roll_pitch_noise_deg_per_sqrt_s = 1.0;
  double imu_gap_heading_noise_deg_per_sqrt_s = 10.0;
  double imu_gap_warn_s = 0.5;  ///< a gap at least this long makes the health a warning
  /** Samples of an axis repeating one non-zero value bit for bit for at least this long are
   *  taken as saturated (imu_flat_top_detector.h) and skipped: the gap they leave is bridged
   *  as any IMU gap. 0: off, the default: only a live sensor's noise makes a flat top a fault
   *  (a noise-free simulated IMU repeats its values too); the shipped pipelines, all for real
   *  or simulated noisy IMUs, set 0.2 s. */
  double imu_saturation_min_duration_s = 0.0;

  // Initial alignment and uncertainty.
  double alignment_min_speed_mps = 3.0;  ///< heading from GNSS course above this speed
  double alignment_max_fix_age_s = 1.0;
  double initial_velocity_sigma_mps = 0.5;
  double initial_roll_pitch_sigma_deg = 2.0;
  double initial_heading_sigma_deg = 5.0;
  double initial_position_sigma_m = 5.0;  ///< for initial_state_from_reference without covariance

  // GNSS.
  std::vector<double> lever_arm_imu_to_gnss_m = {0.0, 0.0, 0.0};  ///< body FLU
  double gnss_default_horizontal_sigma_m = 2.0;  ///< used when a fix has no covariance
  double gnss_default_vertical_sigma_m = 4.0;
  double gnss_covariance_scale = 1.0;  ///< multiplies the reported covariance
  double gnss_min_sigma_m = 0.02;
  /**
   * The share of each fix's variance (reported, or the default) that is time-correlated
   * (multipath that changes with the geometry over tens of seconds, not from fix to fix),
   * estimated as a first-order Gauss-Markov error state with correlation time
   * gnss_correlated_error_time_constant_s; the rest is white. Fused as white noise, a
   * correlated error averages down as if every fix were independent and the position
   * covariance becomes too small (NEES far above its dof). 0: all white (the paper's model).
   */
  double gnss_correlated_error_fraction = 0.0;
  double gnss_correlated_error_time_constant_s = 20.0;  ///< [s]
  /**
   * The learnt GNSS noise scale (gnss_noise_scale_adaptive) applies to the correlated share
   * too: its steady-state variance is gnss_correlated_error_fraction x reported variance x
   * scale, the receiver's error split as the fraction says whatever its size. false: the scale
   * inflates the white share only, so under a large scale (a run of biased fixes) nearly all
   * of the error is fused as white and a constant bias averages down into a confidently
   * wrong position.
   */
  bool gnss_correlated_error_noise_scaled = false;
  bool use_gnss_velocity = true;
  double gnss_velocity_default_sigma_mps = 0.2;  ///< horizontal, when no covariance is given
  /** NMEA-derived velocities (RMC) carry no vertical component (up = 0): weak by default. */
  double gnss_velocity_default_vertical_sigma_mps = 1.0;
  double gnss_velocity_min_sigma_mps = 0.02;
  /** Whether the up component of a GNSS velocity is fused: "auto" skips an up of exactly 0
   *  (speed-and-course velocities, NMEA RMC/VTG, carry none and report 0: fused, even weakly at
   *  10 Hz, it pulls the vertical velocity to level on every grade), "fuse" always, "ignore"
   *  never. The horizontal part is fused either way. */
  std::string gnss_velocity_vertical = "auto";
  /** Latency of the GNSS velocity behind the IMU clock, as vehicle_speed_latency: "fixed" uses
   *  gnss_velocity_latency_s, "estimate" fits it online (LatencyEstimator, starting from
   *  gnss_velocity_latency_s). A receiver's velocity is often filtered (u-blox F9P in
   *  UrbanNav HK: 0.3 s behind its own positions); at 1 m/s² each 0.1 s is 0.1 m/s. */
  std::string gnss_velocity_latency = "fixed";
  double gnss_velocity_latency_s = 0.0;
  /** Scale overconfident reported GNSS covariances from the recent innovations (robust
   *  covariance matching, noise_scale_estimator.h), one scale per fix status; off: the
   *  reported covariance as it is. */
  bool gnss_noise_scale_adaptive = false;
  NoiseScaleParams gnss_noise_scale;
  /** "joint": a fix is one 3-D update (paper eq. 12); "horizontal_vertical": its horizontal and
   *  vertical parts are gated, fused and noise-scaled separately (receivers' vertical errors,
   *  NLOS height jumps and their overconfidence differ from the horizontal ones). */
  std::string gnss_position_test = "joint";

  // Vehicle constraints and speed.
  std::vector<double> imu_mounting_rpy_deg = {0.0, 0.0, 0.0};  ///< imu_link in base_link (FLU)
  /** Prior sigma of the pitch and yaw error of that boresight, estimated from NHC and speed
   *  (states 22, 23); 0: the configured mounting is taken as exact. */
  double imu_mounting_sigma_deg = 0.0;
  std::vector<double> lever_arm_imu_to_rear_axle_m = {0.0, 0.0, 0.0};  ///< body FLU
  bool use_nhc = true;
  double nhc_sigma_lateral_mps = 0.1;
  double nhc_sigma_vertical_mps = 0.1;
  double nhc_update_interval_s = 0.1;
  double nhc_min_speed_mps = 0.5;  ///< below: stationary updates take over
  bool use_zupt = true;
  double zupt_sigma_mps = 0.02;
  double zupt_update_interval_s = 0.1;
  double zupt_max_filter_speed_mps = 1.0;  ///< IMU-detected stops above this speed are ignored
  /** Zero heading rate while stationary (measurement_models.h): once per interval, the mean
   *  raw gyro rate about the vertical minus the Earth rate observes the gyro bias; its noise is
   *  the larger of the grade's angle random walk and the samples' own scatter, averaged. */
  bool use_zihr = true;
  double zihr_update_interval_s = 1.0;
  bool use_vehicle_speed = true;
  double vehicle_speed_sigma_mps = 0.1;  ///< when the message has no variance
  double vehicle_speed_update_interval_s = 0.1;
  /** [s] latency of the speed signal behind the IMU clock: a speed stamped t is taken as the
   *  speed at t - latency and carried to t with the forward acceleration (CAN speeds are often
   *  tens of ms late; at 1 m/s² each 0.1 s is 0.1 m/s of error). Measure it offline, e.g. by
   *  cross-correlating the speed's derivative with the forward accelerometer. */
  double vehicle_speed_latency_s = 0.0;
  /** "fixed": vehicle_speed_latency_s; "estimate": fitted online from the speed's changes
   *  against the propagated velocity (LatencyEstimator), starting from vehicle_speed_latency_s,
   *  and the speed is carried to its stamp with that propagated velocity change. */
  std::string vehicle_speed_latency = "fixed";
  LatencyEstimatorParams latency_estimate;  ///< for both "estimate" modes
  /** "estimate": scale-factor state 21 (random walk); "fixed": vehicle_speed_scale stays put. */
  std::string vehicle_speed_scale_mode = "estimate";
  double vehicle_speed_scale_initial = 0.0;  ///< measured = (1 + k) * true
  double vehicle_speed_scale_sigma = 0.02;
  double vehicle_speed_scale_random_walk_per_sqrt_s = 0.0;

  StationarityParams stationarity;

  // Fault isolation (paper eq. 9-12).
  bool fault_isolation_enabled = true;
  InnovationGateParams gate;
  bool gate_gnss_position = true;
  bool gate_gnss_velocity = true;
  bool gate_vehicle_speed = true;
  bool gate_constraints = false;  ///< ZUPT / ZIHR / NHC
  bool gate_pose = true;
  bool gate_lidar_motion = true;  ///< chi² test of the relative LiDAR poses between clones
  /** Scale the LiDAR relative motions' covariance from the recent innovations (covariance
   *  matching as gnss_noise_scale_adaptive, its own estimator): a registration's Laplace
   *  covariance counts every point as independent, so it is several times too small, and by a
   *  factor that changes with the scene. Off: the covariance as the matcher gave it. */
  bool lidar_motion_noise_scale_adaptive = false;
  NoiseScaleParams lidar_motion_noise_scale;
  /** Past poses kept as stochastic clones for relative (LiDAR) measurements; beyond, the
   *  oldest is dropped (counted). */
  int max_pose_clones = 8;

  // Bookkeeping.
  double max_measurement_latency_s = 0.2;  ///< older measurements are dropped and counted
  /** [s] span of IMU-rate states kept for stateAt(t): a late measurement's innovation uses the
   *  state at its stamp, so the span must cover max_measurement_latency_s (checked); longer only
   *  costs memory (88 B per IMU sample: 10 s at 100 Hz is 88 kB, an hour 32 MB). */
  double state_history_s = 10.0;
  bool store_forward_pass = false;  ///< for the RTS smoother
  int max_decision_records = 1000000;

  template <class V>
  void visit(V& v) {
    v.choice("imu_grade", imu_grade, {"tactical", "consumer", "custom"});
    v.choice("sensor_error_process", sensor_error_process, {"gauss_markov", "random_walk"});
    v.number("custom_accel_bias_instability_mg", custom.accel_bias_instability_mg, 0.0, 100.0);
    v.number("custom_gyro_bias_instability_degph", custom.gyro_bias_instability_degph, 0.0, 1e5);
    v.number("custom_accel_random_walk_mps_per_sqrt_h", custom.accel_random_walk_mps_per_sqrt_h,
             0.0, 10.0);
    v.number("custom_gyro_random_walk_deg_per_sqrt_h", custom.gyro_random_walk_deg_per_sqrt_h, 0.0,
             100.0);
    v.number("custom_accel_bias_correlation_time_s", custom.accel_bias_correlation_time_s, 1.0,
             1e7);
    v.number("custom_gyro_bias_correlation_time_s", custom.gyro_bias_correlation_time_s, 1.0, 1e7);
    v.number("custom_accel_turn_on_bias_mg", custom.accel_turn_on_bias_mg, 0.0, 1000.0);
    v.number("custom_gyro_turn_on_bias_degph", custom.gyro_turn_on_bias_degph, 0.0, 1e6);
    v.number("custom_accel_scale_factor_ppm", custom.accel_scale_factor_ppm, 0.0, 1e5);
    v.number("custom_gyro_scale_factor_ppm", custom.gyro_scale_factor_ppm, 0.0, 1e5);
    v.number("custom_scale_factor_correlation_time_s", custom.scale_factor_correlation_time_s, 1.0,
             1e7);
    v.number("covariance_propagation_interval_s", covariance_propagation_interval_s, 0.0, 1.0);
    v.number("imu_max_gap_s", imu_max_gap_s, 1e-4, 10.0);
    v.number("imu_max_step_s", imu_max_step_s, 1e-4, 1.0);
    v.choice("imu_rate_interpolation", imu_rate_interpolation, {"linear", "quadratic"});
    v.number("imu_gap_velocity_noise_mps_per_sqrt_s", imu_gap_velocity_noise_mps_per_sqrt_s, 0.0,
             100.0);
    v.number("imu_gap_roll_pitch_noise_deg_per_sqrt_s", imu_gap_roll_pitch_noise_deg_per_sqrt_s,
             0.0, 90.0);
    v.number("imu_gap_heading_noise_deg_per_sqrt_s", imu_gap_heading_noise_deg_per_sqrt_s, 0.0,
             180.0);
    v.number("imu_gap_warn_s", imu_gap_warn_s, 0.0, 3600.0);
    v.number("imu_saturation_min_duration_s", imu_saturation_min_duration_s, 0.0, 3600.0);
    v.number("alignment_min_speed_mps", alignment_min_speed_mps, 0.1, 100.0);
    v.number("alignment_max_fix_age_s", alignment_max_fix_age_s, 0.0, 60.0);
    v.number("initial_velocity_sigma_mps", initial_velocity_sigma_mps, 1e-4, 100.0);
    v.number("initial_roll_pitch_sigma_deg", initial_roll_pitch_sigma_deg, 1e-4, 90.0);
    v.number("initial_heading_sigma_deg", initial_heading_sigma_deg, 1e-4, 180.0);
    v.number("initial_position_sigma_m", initial_position_sigma_m, 1e-4, 1e5);
    v.vector("lever_arm_imu_to_gnss_m", lever_arm_imu_to_gnss_m, 3);
    v.number("gnss_default_horizontal_sigma_m", gnss_default_horizontal_sigma_m, 1e-3, 1e4);
    v.number("gnss_default_vertical_sigma_m", gnss_default_vertical_sigma_m, 1e-3, 1e4);
    v.number("gnss_covariance_scale", gnss_covariance_scale, 1e-3, 1e4);
    v.number("gnss_min_sigma_m", gnss_min_sigma_m, 0.0, 100.0);
    v.number("gnss_correlated_error_fraction", gnss_correlated_error_fraction, 0.0, 0.95);
    v.number("gnss_correlated_error_time_constant_s", gnss_correlated_error_time_constant_s, 0.1,
             3600.0);
    v.boolean("gnss_correlated_error_noise_scaled", gnss_correlated_error_noise_scaled);
    v.boolean("use_gnss_velocity", use_gnss_velocity);
    v.number("gnss_velocity_default_sigma_mps", gnss_velocity_default_sigma_mps, 1e-4, 100.0);
    v.number("gnss_velocity_default_vertical_sigma_mps", gnss_velocity_default_vertical_sigma_mps,
             1e-4, 100.0);
    v.number("gnss_velocity_min_sigma_mps", gnss_velocity_min_sigma_mps, 0.0, 100.0);
    v.choice("gnss_velocity_vertical", gnss_velocity_vertical, {"auto", "fuse", "ignore"});
    v.choice("gnss_velocity_latency", gnss_velocity_latency, {"fixed", "estimate"});
    v.number("gnss_velocity_latency_s", gnss_velocity_latency_s, 0.0, 1.0);
    v.choice("gnss_position_test", gnss_position_test, {"joint", "horizontal_vertical"});
    v.boolean("gnss_noise_scale_adaptive", gnss_noise_scale_adaptive);
    v.integer("gnss_noise_scale_window_epochs", gnss_noise_scale.window_epochs, 1, 100000);
    v.integer("gnss_noise_scale_min_epochs", gnss_noise_scale.min_epochs, 1, 100000);
    v.number("gnss_noise_scale_max", gnss_noise_scale.max_scale, 1.0, 1e8);
    v.choice("gnss_noise_scale_learn_from", gnss_noise_scale.learn_from, {"all", "gate_passed"});
    v.choice("gnss_noise_scale_bootstrap", gnss_noise_scale.bootstrap, {"receiver", "own_epoch"});
    v.vector("imu_mounting_rpy_deg", imu_mounting_rpy_deg, 3);
    v.number("imu_mounting_sigma_deg", imu_mounting_sigma_deg, 0.0, 20.0);
    v.vector("lever_arm_imu_to_rear_axle_m", lever_arm_imu_to_rear_axle_m, 3);
    v.boolean("use_nhc", use_nhc);
    v.number("nhc_sigma_lateral_mps", nhc_sigma_lateral_mps, 1e-4, 100.0);
    v.number("nhc_sigma_vertical_mps", nhc_sigma_vertical_mps, 1e-4, 100.0);
    v.number("nhc_update_interval_s", nhc_update_interval_s, 0.0, 10.0);
    v.number("nhc_min_speed_mps", nhc_min_speed_mps, 0.0, 100.0);
    v.boolean("use_zupt", use_zupt);
    v.number("zupt_sigma_mps", zupt_sigma_mps, 1e-5, 10.0);
    v.number("zupt_update_interval_s", zupt_update_interval_s, 0.0, 10.0);
    v.number("zupt_max_filter_speed_mps", zupt_max_filter_speed_mps, 0.0, 100.0);
    v.boolean("use_zihr", use_zihr);
    v.number("zihr_update_interval_s", zihr_update_interval_s, 0.01, 60.0);
    v.boolean("use_vehicle_speed", use_vehicle_speed);
    v.number("vehicle_speed_sigma_mps", vehicle_speed_sigma_mps, 1e-4, 100.0);
    v.number("vehicle_speed_update_interval_s", vehicle_speed_update_interval_s, 0.0, 10.0);
    v.number("vehicle_speed_latency_s", vehicle_speed_latency_s, 0.0, 1.0);
    v.choice("vehicle_speed_latency", vehicle_speed_latency, {"fixed", "estimate"});
    v.number("latency_estimate_max_s", latency_estimate.max_latency_s, 0.02, 2.0);
    v.number("latency_estimate_window_s", latency_estimate.window_s, 1.0, 3600.0);
    v.integer("latency_estimate_min_pairs", latency_estimate.min_pairs, 3, 100000);
    v.number("latency_estimate_max_sigma_s", latency_estimate.max_sigma_s, 0.0, 1.0);
    v.choice("vehicle_speed_scale_mode", vehicle_speed_scale_mode, {"estimate", "fixed"});
    v.number("vehicle_speed_scale_initial", vehicle_speed_scale_initial, -0.5, 0.5);
    v.number("vehicle_speed_scale_sigma", vehicle_speed_scale_sigma, 0.0, 0.5);
    v.number("vehicle_speed_scale_random_walk_per_sqrt_s",
             vehicle_speed_scale_random_walk_per_sqrt_s, 0.0, 0.1);
    v.number("stationary_window_s", stationarity.window_s, 0.01, 10.0);
    v.number("stationary_max_accel_std_mps2", stationarity.max_accel_std_mps2, 0.0, 10.0);
    v.number("stationary_max_gyro_std_radps", stationarity.max_gyro_std_radps, 0.0, 10.0);
    v.number("stationary_max_gyro_mean_radps", stationarity.max_gyro_mean_radps, 0.0, 10.0);
    v.number("stationary_max_speed_mps", stationarity.max_speed_mps, 0.0, 10.0);
    v.number("stationary_speed_timeout_s", stationarity.speed_timeout_s, 0.0, 60.0);
    v.number("stationary_max_gnss_speed_mps", stationarity.max_gnss_speed_mps, 0.0, 100.0);
    v.number("stationary_gnss_speed_timeout_s", stationarity.gnss_speed_timeout_s, 0.0, 60.0);
    v.number("stationary_max_horizontal_accel_mps2", stationarity.max_horizontal_accel_mps2, 0.0,
             100.0);
    v.boolean("fault_isolation_enabled", fault_isolation_enabled);
    v.number("fault_isolation_probability", gate.probability, 0.5, 0.999999);
    v.integer("lockout_rejection_count", gate.lockout_rejection_count, 1, 100000);
    v.number("lockout_min_duration_s", gate.lockout_min_duration_s, 0.0, 3600.0);
    v.number("lockout_max_gap_s", gate.lockout_max_gap_s, 0.0, 3600.0);
    v.number("lockout_covariance_growth_ratio", gate.lockout_covariance_growth_ratio, 1.0, 1e6);
    v.choice("lockout_readmission", gate.lockout_readmission,
             {"by_cause", "inflate_covariance", "inflate_noise"});
    v.number("lockout_min_r_inflation", gate.lockout_min_r_inflation, 1.0, 1e6);
    v.number("lockout_consensus_s", gate.lockout_consensus_s, 0.0, 3600.0);
    v.boolean("gate_gnss_position", gate_gnss_position);
    v.boolean("gate_gnss_velocity", gate_gnss_velocity);
    v.boolean("gate_vehicle_speed", gate_vehicle_speed);
    v.boolean("gate_constraints", gate_constraints);
    v.boolean("gate_pose", gate_pose);
    v.boolean("gate_lidar_motion", gate_lidar_motion);
    v.boolean("lidar_motion_noise_scale_adaptive", lidar_motion_noise_scale_adaptive);
    v.integer("lidar_motion_noise_scale_window_epochs", lidar_motion_noise_scale.window_epochs, 1,
              100000);
    v.integer("lidar_motion_noise_scale_min_epochs", lidar_motion_noise_scale.min_epochs, 1,
              100000);
    v.number("lidar_motion_noise_scale_max", lidar_motion_noise_scale.max_scale, 1.0, 1e8);
    v.choice("lidar_motion_noise_scale_learn_from", lidar_motion_noise_scale.learn_from,
             {"all", "gate_passed"});
    v.integer("max_pose_clones", max_pose_clones, 2, 64);
    v.number("max_measurement_latency_s", max_measurement_latency_s, 0.0, 10.0);
    v.number("state_history_s", state_history_s, 0.0, 1e6);
    v.boolean("store_forward_pass", store_forward_pass);
    v.integer("max_decision_records", max_decision_records, 0, 100000000);
  }
};

/** The effective IMU grade (preset or custom) and the process noise it implies. */
ImuGrade effectiveImuGrade(const InsGnssParams& params);
ProcessNoise processNoiseFromParams(const InsGnssParams& params);

}  // namespace ins_ndt_fdie::ins
