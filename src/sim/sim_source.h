/** @brief SimSource: a scenario as a live SensorSource (IMU, environment-driven GNSS, VLP-16). */
#pragma once

#include "gnss_generator.h"
#include "gnss_error_series.h"
#include "gnss_sky_model.h"
#include "imu_generator.h"
#include "simulation.h"

#include <ins_ndt_fdie/sensor_source.h>
#include <ins_ndt_fdie/trajectory.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * The scenario's `imu` section: the simulated sensor's own error model. `grade` takes the
 * figures of a preset (tactical = paper Table 2, consumer = phone MEMS); `custom` takes them
 * from `errors` (datasheet units, defaults = tactical), so a drive can have errors other than
 * the ones the filter is tuned for.
 */
struct ImuSimParams {
  double rate_hz = 100.0;          ///< samples per second
  std::string grade = "tactical";  ///< tactical, consumer or custom (the figures of `errors`)
  ins::ImuGrade errors = ins::tacticalGradePwrPak7();  ///< used with grade: custom
  bool white_noise = true;
  bool bias_instability = true;
  bool turn_on_bias = true;
  bool scale_factor = true;
  template <class V>
  void visit(V& v) {
    v.number("rate_hz", rate_hz, 50.0, 400.0);
    v.choice("grade", grade, {"tactical", "consumer", "custom"});
    v.section("errors", errors);
    v.boolean("white_noise", white_noise);
    v.boolean("bias_instability", bias_instability);
    v.boolean("turn_on_bias", turn_on_bias);
    v.boolean("scale_factor", scale_factor);
  }
};

/** Topic names of the streams; an empty name turns the stream off (not generated at all). */
struct SimSourceOptions {
  std::string imu_topic = "/imu/data";
  std::string gnss_fix_topic = "/gnss/fix";
  std::string gnss_velocity_topic = "/gnss/vel";
  std::string lidar_topic = "/velodyne_points";
  /** true: outage epochs come out as GnssFix with kNoFix (as a receiver driver publishes them,
   *  for bags); false: they are counted skips ("no_fix_status"), as BagSource treats them. */
  bool emit_no_fix = false;

  /** The pipeline's topics by role (imu, gnss_fix, gnss_velocity, lidar); roles it does not
   *  use get no topic, so those streams are not generated. */
  static SimSourceOptions forTopics(const TopicMap& topics);
};

/** One GNSS epoch as the environment made it (truth for tests and summaries). */
struct SimGnssEpoch {
  Time t = 0.0;  ///< UTC
  SkyObservation sky;
  bool has_fix = false;
  bool nlos = false;      ///< a reflection bias (or replayed error) >= nlos_min_jump_m
  bool replayed = false;  ///< the error is the recorded series' (replay_error_series_csv)
  std::string fault;      ///< type of the injected fault acting at this epoch ("" = none)
  Eigen::Vector3d true_antenna_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_enu_m = Eigen::Vector3d::Zero();  ///< measured - true antenna
  GnssFix fix;
  GnssVelocity velocity;
};

struct GnssEpochCounts {
  size_t epochs = 0, fixes = 0, outages = 0, nlos = 0;
  size_t replayed = 0;  ///< epochs (fix or outage) taken from the recorded error series
  size_t faulted = 0;   ///< epochs inside an injected fault window (gnss.faults)
};

/**
 * Yields the scenario's sensor messages lazily in stamp order (UTC = start_time_s + t):
 * IMU samples, GNSS fix + velocity pairs, LiDAR sweeps (stamped at the sweep start). Every
 * random draw derives from the scenario seed, so two sources of one scenario are identical.
 */
class SimSource : public SensorSource {
 public:
  explicit SimSource(Simulation simulation, SimSourceOptions options = {});
  static std::unique_ptr<SimSource> fromFile(const std::string& scenario_path,
                                             SimSourceOptions options = {});

  std::optional<SensorMessage> next() override;
  std::pair<Time, Time> timeSpan() const override;
  const InputStats& stats() const override { return stats_; }
  /** base_link -> velodyne (LiDAR mounting), base_link -> gnss_link (antenna lever arm). */
  std::vector<StaticTransform> staticTransforms() const override;

  const Simulation& simulation() const { return simulation_; }
  const ImuSimParams& imuParams() const { return imu_params_; }
  const GnssSimParams& gnssParams() const { return gnss_params_; }
  const std::vector<SatelliteDirection>& sky() const { return sky_; }
  const GnssEpochCounts& gnssCounts() const { return gnss_counts_; }
  /** The GNSS epoch behind the last fix message (or outage). */
  const SimGnssEpoch& lastGnssEpoch() const { return last_gnss_; }
  size_t sweepsEmitted() const { return sweeps_emitted_; }
  size_t pointsEmitted() const { return points_emitted_; }
  double utc(double scenario_t) const { return start_time_s_ + scenario_t; }

  /** One GNSS epoch at scenario time t (advances the error processes). */
  SimGnssEpoch gnssEpochAt(double scenario_t);

 private:
  enum class Stream { kImu, kGnss, kLidar, kNone };
  Stream nextStream(double& scenario_t) const;
  SensorMessage imuMessage(double scenario_t);
  std::optional<SensorMessage> gnssMessage(double scenario_t);
  SensorMessage lidarMessage();
  /** The environment's epoch (sky model or replayed series), before injected faults. */
  SimGnssEpoch modelledGnssEpochAt(double scenario_t);
  /** Whether the recorded error series replaces the sky model's error at scenario time t. */
  bool replaysAt(double scenario_t) const;

  Simulation simulation_;
  SimSourceOptions options_;
  ImuSimParams imu_params_;
  GnssSimParams gnss_params_;
  Datum datum_;
  double start_time_s_ = 0.0;
  std::unique_ptr<ImuGenerator> imu_;
  std::unique_ptr<GnssGenerator> gnss_;
  std::vector<SatelliteDirection> sky_;
  std::optional<GnssErrorSeries> replay_series_;
  std::unique_ptr<GnssFaultInjector> faults_;
  std::vector<Segment> segments_;
  double open_sky_hdop_ = 1.0, open_sky_vdop_ = 1.0;
  size_t imu_count_ = 0, gnss_count_ = 0, sweep_count_ = 0;
  size_t imu_index_ = 0, gnss_index_ = 0, sweep_index_ = 0;
  std::optional<SensorMessage> pending_velocity_;
  SimGnssEpoch last_gnss_;
  GnssEpochCounts gnss_counts_;
  size_t sweeps_emitted_ = 0, points_emitted_ = 0;
  InputStats stats_;
};

/** The body truth every 1/rate_hz s as reference CSV records (UTC, geodetic, FRD/NED). */
Trajectory truthReference(const Simulation& simulation, double rate_hz);
/** Writes start_s,end_s,label (UTC seconds) of the route's segments. Throws on I/O failure. */
void writeSegmentsCsv(const std::string& path, const Simulation& simulation);

}  // namespace ins_ndt_fdie::sim
