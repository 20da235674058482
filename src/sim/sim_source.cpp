/** @brief SimSource: lazy, stamp-ordered IMU, GNSS and LiDAR messages of a scenario. */
#include "sim_source.h"

#include "route_trajectory.h"

#include <ins_ndt_fdie/attitude.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace ins_ndt_fdie::sim {
namespace {

/** Seed streams of the sensors, all derived from the scenario seed (fixed, documented order). */
constexpr uint64_t kSeedStride = 7919;
enum SeedStream : uint64_t { kImuSeed = 1, kGnssSeed = 2, kSkySeed = 3 };
uint64_t derivedSeed(int scenario_seed, SeedStream stream) {
  return static_cast<uint64_t>(scenario_seed) * kSeedStride + stream;
}

/** The generator's error figures: the preset of `grade`, or `errors` with grade custom. */
ImuGeneratorParams imuGeneratorParams(const ImuSimParams& p, bool errors_given, int seed) {
  ImuGeneratorParams g;
  g.rate_hz = p.rate_hz;
  if (p.grade == "custom") {
    g.errors = p.errors;
    g.errors.name = "custom";
  } else if (errors_given) {
    throw ConfigError("imu.errors: used only with grade: custom (grade is " + p.grade + ")");
  } else if (!ins::imuGradeByName(p.grade, g.errors)) {
    throw ConfigError("imu.grade: unknown grade " + p.grade);
  }
  g.white_noise = p.white_noise;
  g.bias_instability = p.bias_instability;
  g.turn_on_bias = p.turn_on_bias;
  g.scale_factor = p.scale_factor;
  g.seed = derivedSeed(seed, kImuSeed);
  return g;
}

GnssFixStatus statusByName(const std::string& name) {
  if (name == "single") return GnssFixStatus::kSingle;
  if (name == "sbas") return GnssFixStatus::kSbas;
  return GnssFixStatus::kDgnss;
}

/** The generator supplies the open-sky DGNSS processes; the sky model scales them. */
GnssGeneratorParams gnssGeneratorParams(const GnssSimParams& p, int seed) {
  GnssGeneratorParams g;
  g.rate_hz = p.rate_hz;
  g.lever_arm_imu_to_gnss_m = p.lever_arm_body_to_gnss_m;
  g.status = statusByName(p.status);
  g.white_sigma_horizontal_m = p.open_sky_sigma_horizontal_m;
  g.white_sigma_vertical_m = p.open_sky_sigma_vertical_m;
  g.multipath_sigma_horizontal_m = p.multipath_sigma_horizontal_m;
  g.multipath_sigma_vertical_m = p.multipath_sigma_vertical_m;
  g.multipath_time_constant_s = p.multipath_time_constant_s;
  g.nlos_probability_per_epoch = 0.0;  // NLOS comes from the sky model, not at random
  g.report_covariance = true;
  g.reported_sigma_horizontal_m = p.reported_sigma_horizontal_m;
  g.reported_sigma_vertical_m = p.reported_sigma_vertical_m;
  g.velocity_white_sigma_mps = p.velocity_sigma_mps;
  g.reported_velocity_sigma_mps = p.reported_velocity_sigma_mps;
  g.seed = derivedSeed(seed, kGnssSeed);
  return g;
}

size_t sampleCount(double duration_s, double rate_hz) {
  return static_cast<size_t>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

}  // namespace

SimSource::SimSource(Simulation simulation, SimSourceOptions options)
    : simulation_(std::move(simulation)), options_(std::move(options)) {
  const Scenario& scenario = simulation_.scenario();
  imu_params_ = loadParams<ImuSimParams>(scenario.imu_section, scenario.source + ": imu");
  gnss_params_ = loadGnssSimParams(scenario.gnss_section, scenario.source + ": gnss");
  const ScenarioHeader& h = scenario.header;
  const Geodetic origin{h.origin_latitude_deg, h.origin_longitude_deg, h.origin_height_m};
  datum_ = Datum::fromOrigin(origin);
  start_time_s_ = h.start_time_s;
  faults_ = std::make_unique<GnssFaultInjector>(gnss_params_.faults, datum_);
  imu_ = std::make_unique<ImuGenerator>(
      origin, imuGeneratorParams(imu_params_, scenario.imu_section.has("errors"), h.seed));
  gnss_ = std::make_unique<GnssGenerator>(origin, gnssGeneratorParams(gnss_params_, h.seed));
  sky_ = makeSky(gnss_params_.satellite_count, gnss_params_.elevation_mask_deg,
                 derivedSeed(h.seed, kSkySeed));
  std::vector<Eigen::Vector3d> all_satellites;
  for (const auto& s : sky_) all_satellites.push_back(s.unitEnu());
  if (!dilutionOfPrecision(all_satellites, open_sky_hdop_, open_sky_vdop_))
    throw ConfigError(scenario.source + ": gnss: the satellite sky has no solvable geometry");
  if (!gnss_params_.replay_error_series_csv.empty()) {
    std::filesystem::path series = gnss_params_.replay_error_series_csv;
    if (series.is_relative())
      series = std::filesystem::path(scenario.source).parent_path() / series;
    try {
      replay_series_ = GnssErrorSeries::fromCsv(series.string());
    } catch (const std::exception& e) {
      throw ConfigError(scenario.source + ": gnss: replay_error_series_csv: " + e.what());
    }
    segments_ = simulation_.segments();
  }
  const double duration_s = simulation_.duration();
  imu_count_ = sampleCount(duration_s, imu_params_.rate_hz);
  gnss_count_ = sampleCount(duration_s, gnss_params_.rate_hz);
  sweep_count_ = simulation_.sweepCount();
}

std::unique_ptr<SimSource> SimSource::fromFile(const std::string& scenario_path,
                                               SimSourceOptions options) {
  return std::make_unique<SimSource>(Simulation::fromFile(scenario_path), std::move(options));
}

std::pair<Time, Time> SimSource::timeSpan() const {
  return {utc(0.0), utc(simulation_.duration())};
}

SimSource::Stream SimSource::nextStream(double& scenario_t) const {
  Stream best = Stream::kNone;
  scenario_t = std::numeric_limits<double>::infinity();
  const auto consider = [&](Stream stream, size_t index, size_t count, double rate_hz) {
    if (index >= count) return;
    const double t = static_cast<double>(index) / rate_hz;
    if (t < scenario_t) scenario_t = t, best = stream;  // ties: IMU, then GNSS, then LiDAR
  };
  if (!options_.imu_topic.empty())
    consider(Stream::kImu, imu_index_, imu_count_, imu_params_.rate_hz);
  if (!options_.gnss_fix_topic.empty() || !options_.gnss_velocity_topic.empty())
    consider(Stream::kGnss, gnss_index_, gnss_count_, gnss_params_.rate_hz);
  if (!options_.lidar_topic.empty())
    consider(Stream::kLidar, sweep_index_, sweep_count_, simulation_.lidar().params().rate_hz);
  return best;
}

std::optional<SensorMessage> SimSource::next() {
  if (pending_velocity_) {
    std::optional<SensorMessage> out = std::move(pending_velocity_);
    pending_velocity_.reset();
    return out;
  }
  while (true) {
    double scenario_t = 0.0;
    switch (nextStream(scenario_t)) {
      case Stream::kImu:
        return imuMessage(scenario_t);
      case Stream::kLidar:
        return lidarMessage();
      case Stream::kGnss:
        if (auto fix = gnssMessage(scenario_t)) return fix;
        continue;  // an outage that is not emitted: counted, go on
      case Stream::kNone:
        return std::nullopt;
    }
  }
}

SensorMessage SimSource::imuMessage(double scenario_t) {
  ++imu_index_;
  const VehicleState state = simulation_.route().stateAt(scenario_t);
  SensorMessage msg{options_.imu_topic, imu_->sample(toTrajectorySample(state, start_time_s_))};
  stats_.countAccepted(msg.stream);
  return msg;
}

std::optional<SensorMessage> SimSource::gnssMessage(double scenario_t) {
  ++gnss_index_;
  last_gnss_ = gnssEpochAt(scenario_t);
  if (!last_gnss_.has_fix) {
    if (options_.gnss_fix_topic.empty()) return std::nullopt;
    if (!options_.emit_no_fix) {
      stats_.countSkip(options_.gnss_fix_topic, "no_fix_status");
      return std::nullopt;
    }
    stats_.countAccepted(options_.gnss_fix_topic);
    return SensorMessage{options_.gnss_fix_topic, last_gnss_.fix};
  }
  SensorMessage velocity{options_.gnss_velocity_topic, last_gnss_.velocity};
  if (options_.gnss_fix_topic.empty()) {
    if (velocity.stream.empty()) return std::nullopt;
    stats_.countAccepted(velocity.stream);
    return velocity;
  }
  stats_.countAccepted(options_.gnss_fix_topic);
  if (!velocity.stream.empty()) {
    stats_.countAccepted(velocity.stream);
    pending_velocity_ = std::move(velocity);
  }
  return SensorMessage{options_.gnss_fix_topic, last_gnss_.fix};
}

SensorMessage SimSource::lidarMessage() {
  SimulatedSweep sweep = simulation_.sweep(sweep_index_++);
  auto scan = std::make_shared<LidarScan>(std::move(sweep.scan));
  scan->t = utc(scan->t);
  ++sweeps_emitted_;
  points_emitted_ += scan->points.size();
  stats_.countAccepted(options_.lidar_topic);
  return SensorMessage{options_.lidar_topic, std::shared_ptr<const LidarScan>(std::move(scan))};
}

SimSourceOptions SimSourceOptions::forTopics(const TopicMap& topics) {
  const auto topic = [&topics](const std::string& role) {
    const auto found = topics.topic_by_role.find(role);
    return found == topics.topic_by_role.end() ? std::string() : found->second;
  };
  SimSourceOptions options;
  options.imu_topic = topic("imu");
  options.gnss_fix_topic = topic("gnss_fix");
  options.gnss_velocity_topic = topic("gnss_velocity");
  options.lidar_topic = topic("lidar");
  return options;
}

bool SimSource::replaysAt(double scenario_t) const {
  if (!replay_series_) return false;
  if (gnss_params_.replay_on_segment == "all") return true;
  for (const Segment& s : segments_)
    if (scenario_t >= s.t_start_s && scenario_t < s.t_end_s)
      return s.label == gnss_params_.replay_on_segment;
  return false;
}

SimGnssEpoch SimSource::gnssEpochAt(double scenario_t) {
  SimGnssEpoch out = modelledGnssEpochAt(scenario_t);
  GnssReceiverOutput receiver{out.has_fix, out.fix, out.velocity, out.error_enu_m};
  if (const GnssFaultParams* fault = faults_->apply(scenario_t, out.true_antenna_enu_m, receiver)) {
    out.fault = fault->type;
    out.has_fix = receiver.has_fix;
    out.fix = receiver.fix;
    out.velocity = receiver.velocity;
    out.error_enu_m = receiver.error_enu_m;
    ++gnss_counts_.faulted;
  }
  ++gnss_counts_.epochs;
  if (out.replayed) ++gnss_counts_.replayed;
  if (!out.has_fix) ++gnss_counts_.outages;
  if (out.has_fix) ++gnss_counts_.fixes;
  if (out.has_fix && out.nlos) ++gnss_counts_.nlos;
  return out;
}

SimGnssEpoch SimSource::modelledGnssEpochAt(double scenario_t) {
  const VehicleState state = simulation_.route().stateAt(scenario_t);
  const TrajectorySample truth = toTrajectorySample(state, start_time_s_);
  const GnssEpoch open_sky = gnss_->step(truth, 1.0 / gnss_params_.rate_hz);
  SimGnssEpoch out;
  out.t = truth.t;
  out.true_antenna_enu_m = open_sky.true_antenna_enu_m;
  out.sky = observeSky(simulation_.rayCaster(), out.true_antenna_enu_m, sky_, gnss_params_);
  out.fix.t = out.velocity.t = out.t;
  std::optional<Eigen::Vector3d> replayed_error;
  if (replaysAt(scenario_t)) {
    out.replayed = true;
    replayed_error = replay_series_->at(gnss_params_.replay_time_offset_s + scenario_t);
    // The recording decides availability (its gaps are the real receiver's outages), except
    // under a roof, where no satellite at all is tracked.
    out.sky.has_fix = replayed_error && out.sky.visible + out.sky.nlos > 0;
  }
  if (!out.sky.has_fix) {
    out.fix.status = GnssFixStatus::kNoFix;
    return out;
  }
  // Receiver noise grows with the dilution of precision of the satellites still tracked.
  // (A replayed fix under a sky without a solvable geometry gets the largest ratio.)
  const double max_ratio = gnss_params_.max_dop_ratio;
  const double ratio_h =
      out.sky.hdop > 0 ? std::min(out.sky.hdop / open_sky_hdop_, max_ratio) : max_ratio;
  const double ratio_v =
      out.sky.vdop > 0 ? std::min(out.sky.vdop / open_sky_vdop_, max_ratio) : max_ratio;
  const Eigen::Vector3d noise = open_sky.position_error_enu_m;
  const Eigen::Vector3d nlos_bias = limitNlosBias(out.sky.nlos_bias_enu_m, gnss_params_);
  out.error_enu_m =
      Eigen::Vector3d(ratio_h * noise.x(), ratio_h * noise.y(), ratio_v * noise.z()) + nlos_bias;
  out.nlos = out.sky.nlos_bias_enu_m.norm() >= gnss_params_.nlos_min_jump_m;
  if (replayed_error) {  // the recorded error holds noise, multipath and NLOS together
    out.error_enu_m = *replayed_error;
    out.nlos = replayed_error->head<2>().norm() >= gnss_params_.nlos_min_jump_m;
  }
  out.has_fix = true;
  // The fix: geodetic of the measured antenna; the reported covariance knows DOP, not NLOS.
  out.fix = open_sky.fix;
  const Geodetic measured = datum_.toGeodetic(out.true_antenna_enu_m + out.error_enu_m);
  out.fix.latitude_deg = measured.latitude_deg;
  out.fix.longitude_deg = measured.longitude_deg;
  out.fix.height_m = measured.height_m;
  const Eigen::Vector3d dop_scale(ratio_h, ratio_h, ratio_v);
  out.fix.covariance_enu_m2 =
      dop_scale.asDiagonal() * open_sky.fix.covariance_enu_m2 * dop_scale.asDiagonal();
  // Velocity: the generator's Doppler noise, scaled the same way.
  const Eigen::Vector3d lever(gnss_params_.lever_arm_body_to_gnss_m.data());
  const Eigen::Vector3d true_velocity =
      truth.velocity_enu_mps + truth.q_enu_from_flu * truth.angular_rate_flu_radps.cross(lever);
  out.velocity = open_sky.velocity;
  out.velocity.velocity_enu_mps =
      true_velocity + ratio_h * (open_sky.velocity.velocity_enu_mps - true_velocity);
  out.velocity.covariance_enu_m2ps2 *= ratio_h * ratio_h;
  return out;
}

Trajectory truthReference(const Simulation& simulation, double rate_hz) {
  const ScenarioHeader& h = simulation.scenario().header;
  const Datum datum =
      Datum::fromOrigin({h.origin_latitude_deg, h.origin_longitude_deg, h.origin_height_m});
  Trajectory out;
  for (const VehicleState& state : simulation.referenceTrajectory(rate_hz)) {
    TrajectoryRecord r;
    r.time_s = h.start_time_s + state.t;
    r.position = datum.toGeodetic(state.position_enu_m);
    r.vel_east_mps = state.velocity_enu_mps.x();
    r.vel_north_mps = state.velocity_enu_mps.y();
    r.vel_up_mps = state.velocity_enu_mps.z();
    const EulerNedDeg euler = eulerNedFromEnuFlu(state.attitude);
    r.roll_deg = euler.roll_deg;
    r.pitch_deg = euler.pitch_deg;
    r.heading_deg = euler.heading_deg;
    out.push_back(r);
  }
  return out;
}

void writeSegmentsCsv(const std::string& path, const Simulation& simulation) {
  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot write the segments file");
  const double start_time_s = simulation.scenario().header.start_time_s;
  file << "start_s,end_s,label\n";
  file.precision(3);
  file << std::fixed;
  for (const Segment& segment : simulation.segments())
    file << start_time_s + segment.t_start_s << "," << start_time_s + segment.t_end_s << ","
         << segment.label << "\n";
  if (!file) throw std::runtime_error(path + ": write failed");
}

std::vector<StaticTransform> SimSource::staticTransforms() const {
  StaticTransform lidar{"base_link", simulation_.lidar().params().frame_id,
                        simulation_.lidar().bodyToLidar()};
  StaticTransform gnss{"base_link", "gnss_link", Eigen::Isometry3d::Identity()};
  gnss.parent_from_child.translation() =
      Eigen::Vector3d(gnss_params_.lever_arm_body_to_gnss_m.data());
  StaticTransform imu{"base_link", "imu_link", Eigen::Isometry3d::Identity()};
  return {lidar, imu, gnss};
}

}  // namespace ins_ndt_fdie::sim
