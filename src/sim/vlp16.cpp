/** @brief VLP-16 sweep generation: per-firing poses, ray casting, noise, intensity, ring, time. */
#include "vlp16.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

namespace ins_ndt_fdie::sim {
bool echoDetectable(double range_m, double reflectivity, double cos_incidence,
                    double range_at_10pct_m) {
  if (range_at_10pct_m <= 0.0) return true;
  const double echo = reflectivity * cos_incidence / 0.1;  // relative to the 10 % target
  return range_m * range_m <= range_at_10pct_m * range_at_10pct_m * echo;
}

namespace {

constexpr double kDeg = M_PI / 180.0;

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

const std::array<double, 16>& vlp16ElevationsDeg() {
  static const std::array<double, 16> elevations = {-15, 1, -13, 3,  -11, 5,  -9, 7,
                                                    -7,  9, -5,  11, -3,  13, -1, 15};
  return elevations;
}

const std::array<uint16_t, 16>& vlp16RingOfLaser() {
  static const std::array<uint16_t, 16> rings = [] {
    std::array<uint16_t, 16> r{};
    const auto& e = vlp16ElevationsDeg();
    for (size_t i = 0; i < 16; ++i)
      r[i] = static_cast<uint16_t>(
          std::count_if(e.begin(), e.end(), [&](double x) { return x < e[i]; }));
    return r;
  }();
  return rings;
}

std::vector<double> readMrptCalibrationElevationsDeg(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open the calibration file");
  std::stringstream text;
  text << f.rdbuf();
  const std::string s = text.str();
  static const std::regex tag("<vertCorrection_>([-+0-9.eE]+)</vertCorrection_>");
  std::vector<double> out;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tag);
       it != std::sregex_iterator() && out.size() < 16; ++it)
    out.push_back(std::stod((*it)[1].str()));
  return out;
}

Vlp16Simulator::Vlp16Simulator(const LidarParams& params, uint64_t seed)
    : params_(params),
      seed_(seed),
      columns_(static_cast<size_t>(std::lround(360.0 / params.azimuth_step_deg))) {
  const auto& la = params.lever_arm_body_to_lidar_m;
  const auto& bs = params.boresight_body_to_lidar_deg;
  body_to_lidar_ = Eigen::Isometry3d::Identity();
  body_to_lidar_.translation() = Eigen::Vector3d(la[0], la[1], la[2]);
  body_to_lidar_.linear() = (Eigen::AngleAxisd(bs[2] * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(bs[1] * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(bs[0] * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  for (size_t i = 0; i < 16; ++i) {
    cos_elev_[i] = std::cos(vlp16ElevationsDeg()[i] * kDeg);
    sin_elev_[i] = std::sin(vlp16ElevationsDeg()[i] * kDeg);
  }
}

size_t Vlp16Simulator::sweepCount(double duration_s) const {
  return static_cast<size_t>(std::floor(duration_s * params_.rate_hz + 1e-9));
}

namespace {

/** Gaussian and uniform draws for one return: three raw 64-bit draws, a Box-Muller pair. */
ReturnNoise drawNoise(std::mt19937_64& rng) {
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const uint64_t a = rng(), b = rng(), c = rng();
  const double u1 = static_cast<double>((a >> 11) + 1) * kScale;  // (0, 1]: log is finite
  const double u2 = static_cast<double>(b >> 11) * kScale;
  const double r = std::sqrt(-2.0 * std::log(u1));
  return {r * std::cos(2.0 * M_PI * u2), r * std::sin(2.0 * M_PI * u2),
          static_cast<double>(c >> 11) * kScale};
}

/** A moving object and the azimuth window (clockwise from forward) where it may appear. */
struct MoverWindow {
  const MovingObject* mover;
  double azimuth_rad, half_width_rad;
};

std::vector<MoverWindow> moverWindows(const World& world, const Eigen::Isometry3d& sensor_start,
                                      double t0, double sweep_s, double max_range_m) {
  std::vector<MoverWindow> windows;
  const Eigen::Isometry3d to_sensor = sensor_start.inverse();
  for (const auto& m : world.moving_objects) {
    const Primitive box = m.at(t0, world.ground);
    const Eigen::Vector3d local = to_sensor * box.center_m;
    const double distance = local.head<2>().norm();
    // Margin: the object's half diagonal plus how far it and the ego (<= 20 m/s) can move.
    const double reach = box.half_extent_m.head<2>().norm() + (m.speed_mps + 20.0) * sweep_s;
    if (distance > max_range_m + reach) continue;
    const double half = distance <= reach ? M_PI : std::asin(reach / distance) + 0.06;
    windows.push_back({&m, -std::atan2(local.y(), local.x()), half});
  }
  return windows;
}

double angleBetween(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * M_PI);
  return std::abs(d);
}

/** The movers whose window covers this azimuth, posed at the column time. */
void moversInColumn(const std::vector<MoverWindow>& windows, double azimuth_rad, double t,
                    const World& world, std::vector<Primitive>& boxes,
                    std::vector<int32_t>& world_index) {
  boxes.clear();
  world_index.clear();
  for (const auto& w : windows) {
    if (angleBetween(azimuth_rad, w.azimuth_rad) > w.half_width_rad) continue;
    boxes.push_back(w.mover->at(t, world.ground));
    world_index.push_back(static_cast<int32_t>(w.mover - world.moving_objects.data()));
  }
}

}  // namespace

void Vlp16Simulator::emitReturn(const Ray& ray, const Eigen::Vector3d& dir_sensor, const Hit& hit,
                                const ReturnNoise& noise, size_t laser, double time_offset_s,
                                const Eigen::Isometry3d& start_inverse, SimulatedSweep& out) const {
  const double range = std::max(0.0, hit.t + params_.range_noise_std_m * noise.range_normal);
  // Lambertian return: reflectivity times the cosine of the incidence angle.
  const double cos_incidence = std::abs(hit.normal.dot(ray.direction));
  const double intensity = 255.0 * hit.reflectivity * cos_incidence +
                           params_.intensity_noise_std * noise.intensity_normal;
  LidarPoint point;
  const Eigen::Vector3d local = dir_sensor * range;  // the sensor frame at the firing time
  point.x = static_cast<float>(local.x());
  point.y = static_cast<float>(local.y());
  point.z = static_cast<float>(local.z());
  point.intensity = static_cast<float>(std::round(std::clamp(intensity, 0.0, 255.0)));  // 8 bit
  point.ring = vlp16RingOfLaser()[laser];
  point.time_offset_s = static_cast<float>(time_offset_s);
  out.scan.points.push_back(point);
  out.hit_ids.push_back(hit.primitive_id);
  if (!params_.produce_undistorted) return;
  const Eigen::Vector3d at_start = start_inverse * (ray.origin + ray.direction * range);
  point.x = static_cast<float>(at_start.x());
  point.y = static_cast<float>(at_start.y());
  point.z = static_cast<float>(at_start.z());
  out.undistorted.points.push_back(point);
}

SimulatedSweep Vlp16Simulator::sweep(size_t index, const Route& route,
                                     const RayCaster& caster) const {
  const double t0 = index * sweepPeriod(), column_s = sweepPeriod() / columns_;
  std::mt19937_64 rng(splitmix64(seed_ ^ splitmix64(index + 0x5EED)));
  // Sensor poses at every column boundary; firings in between are interpolated (the motion
  // within 55 us is linear to 1e-9 m, so normalized lerp equals slerp to 1e-12).
  std::vector<Eigen::Vector3d> position(columns_ + 1);
  std::vector<Eigen::Quaterniond> rotation(columns_ + 1);
  for (size_t c = 0; c <= columns_; ++c) {
    const Eigen::Isometry3d pose = route.poseAt(t0 + c * column_s) * body_to_lidar_;
    position[c] = pose.translation();
    rotation[c] = Eigen::Quaterniond(pose.linear());
    if (c > 0 && rotation[c].dot(rotation[c - 1]) < 0) rotation[c].coeffs() *= -1.0;
  }
  Eigen::Isometry3d sensor_start = Eigen::Isometry3d::Identity();
  sensor_start.linear() = rotation[0].toRotationMatrix();
  sensor_start.translation() = position[0];
  const Eigen::Isometry3d start_inverse = sensor_start.inverse();
  const auto windows =
      moverWindows(caster.world(), sensor_start, t0, sweepPeriod(), params_.max_range_m);
  std::vector<Primitive> dynamic;
  std::vector<int32_t> dynamic_index;
  SimulatedSweep out;
  out.scan.t = out.undistorted.t = t0;
  out.scan.frame_id = out.undistorted.frame_id = params_.frame_id;
  out.scan.has_point_time = out.undistorted.has_point_time = true;
  out.scan.points.reserve(columns_ * 16);
  out.hit_ids.reserve(columns_ * 16);
  if (params_.produce_undistorted) out.undistorted.points.reserve(columns_ * 16);
  for (size_t c = 0; c < columns_; ++c) {
    // Clockwise rotation seen from above: azimuth grows clockwise, i.e. towards -y.
    const double azimuth = (params_.sweep_start_azimuth_deg + c * params_.azimuth_step_deg) * kDeg;
    moversInColumn(windows, azimuth, t0 + (c + 0.5) * column_s, caster.world(), dynamic,
                   dynamic_index);
    const double cos_az = std::cos(azimuth), sin_az = -std::sin(azimuth);
    for (size_t laser = 0; laser < 16; ++laser) {
      const double dt = laser * kLaserInterval_s, frac = dt / column_s;
      const Eigen::Vector3d dir_sensor(cos_elev_[laser] * cos_az, cos_elev_[laser] * sin_az,
                                       sin_elev_[laser]);
      Eigen::Quaterniond q;
      q.coeffs() = (1.0 - frac) * rotation[c].coeffs() + frac * rotation[c + 1].coeffs();
      q.normalize();
      Ray ray;
      ray.origin = position[c] + frac * (position[c + 1] - position[c]);
      ray.direction = q * dir_sensor;
      Hit hit = caster.cast(ray, params_.max_range_m, dynamic);
      if (hit.primitive_id >= RayCaster::kDynamicIdOffset)  // report the world's mover index
        hit.primitive_id = RayCaster::kDynamicIdOffset +
                           dynamic_index[hit.primitive_id - RayCaster::kDynamicIdOffset];
      ++out.rays_cast;
      if (!hit.valid() || hit.t < params_.min_range_m) continue;  // no return: not written
      if (!echoDetectable(hit.t, hit.reflectivity, std::abs(hit.normal.dot(ray.direction)),
                          params_.range_at_10pct_reflectivity_m))
        continue;
      const ReturnNoise noise = drawNoise(rng);
      if (noise.uniform < params_.dropout_probability) continue;
      emitReturn(ray, dir_sensor, hit, noise, laser, c * column_s + dt, start_inverse, out);
    }
  }
  return out;
}

}  // namespace ins_ndt_fdie::sim
