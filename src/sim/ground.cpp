/** @brief Terrain profiles built from quintic smoothsteps (C2), so road grade changes smoothly. */
#include "ground.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::sim {
namespace {

/** Quintic smoothstep and its first two derivatives with respect to u in [0, 1]. */
double smoothstep5(double u, int derivative) {
  if (u <= 0.0 || u >= 1.0) return (derivative == 0 && u >= 1.0) ? 1.0 : 0.0;
  switch (derivative) {
    case 0:
      return u * u * u * (u * (6.0 * u - 15.0) + 10.0);
    case 1:
      return 30.0 * u * u * (1.0 - u) * (1.0 - u);
    default:
      return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
  }
}

}  // namespace

GroundModel::GroundModel(const WorldParams& world) {
  for (const auto& r : world.ground_ramps) {
    (r.axis == "x" ? ramps_x_ : ramps_y_).push_back({r.at_m, r.rise_m, 1.0 / r.length_m});
    max_slope_ += 1.875 * std::abs(r.rise_m) / r.length_m;
  }
  ravine_x_m_ = world.trench_x_m;
  ravine_width_m_ = world.trench_width_m;
  ravine_depth_m_ = world.trench_depth_m;
  if (hasRavine()) max_slope_ += 1.875 * ravine_depth_m_ / kRavineBank_m;
}

double GroundModel::rampSum(const std::vector<Ramp>& ramps, double u, int derivative) {
  double sum = 0.0;
  for (const auto& r : ramps) {
    const double x = (u - r.at_m) * r.inv_length + 0.5;
    const double scale =
        derivative == 0 ? 1.0 : (derivative == 1 ? r.inv_length : r.inv_length * r.inv_length);
    sum += r.rise_m * smoothstep5(x, derivative) * scale;
  }
  return sum;
}

double GroundModel::ravineDepth(double x) const {
  if (!hasRavine()) return 0.0;
  const double from_edge = std::abs(x - ravine_x_m_) - 0.5 * ravine_width_m_;
  return ravine_depth_m_ * (1.0 - smoothstep5(from_edge / kRavineBank_m, 0));
}

double GroundModel::ravineDepthSlope(double x) const {
  if (!hasRavine()) return 0.0;
  const double from_edge = std::abs(x - ravine_x_m_) - 0.5 * ravine_width_m_;
  const double side = x >= ravine_x_m_ ? 1.0 : -1.0;
  return -ravine_depth_m_ * smoothstep5(from_edge / kRavineBank_m, 1) * side / kRavineBank_m;
}

Eigen::Vector3d GroundModel::terrainNormal(double x, double y) const {
  const double gx = profileX(x, 1) - ravineDepthSlope(x);
  const double gy = profileY(y, 1);
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

Eigen::Vector2d GroundModel::bounds1d(double u0, double u1, bool along_x) const {
  // Sampled every 0.5 m; between samples a function of slope <= max_slope_ moves at most
  // 0.25 * max_slope_, which the margin covers.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const int n = std::max(1, static_cast<int>(std::ceil((u1 - u0) / 0.5)));
  for (int i = 0; i <= n; ++i) {
    const double u = u0 + (u1 - u0) * i / n;
    const double z = along_x ? profileX(u, 0) - ravineDepth(u) : profileY(u, 0);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  const double margin = 0.25 * max_slope_ + 1e-3;
  return {lo - margin, hi + margin};
}

Eigen::Vector2d GroundModel::terrainBounds(double x0, double x1, double y0, double y1) const {
  return bounds1d(x0, x1, true) + bounds1d(y0, y1, false);
}

}  // namespace ins_ndt_fdie::sim
