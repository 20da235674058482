/** @brief Smooth analytic terrain: road height from gentle ramps, a ravine crossed by bridges. */
#pragma once

#include "scenario.h"

#include <Eigen/Core>

#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * Terrain z = fx(x) + fy(y) - ravine(x). The road surface (what the vehicle drives on) omits
 * the ravine: bridges carry the road across it. Separable profiles keep height, gradient and
 * curvature analytic, so the vehicle's pitch and vertical acceleration are exact derivatives.
 */
class GroundModel {
 public:
  GroundModel() = default;
  explicit GroundModel(const WorldParams& world);

  double roadHeight(double x, double y) const { return profileX(x, 0) + profileY(y, 0); }
  Eigen::Vector2d roadGradient(double x, double y) const {
    return {profileX(x, 1), profileY(y, 1)};
  }
  /** d2z/dx2 and d2z/dy2 (the mixed term is zero for separable profiles). */
  Eigen::Vector2d roadCurvature(double x, double y) const {
    return {profileX(x, 2), profileY(y, 2)};
  }
  /** Height of the visible terrain (the ravine floor inside the ravine). */
  double terrainHeight(double x, double y) const { return roadHeight(x, y) - ravineDepth(x); }
  Eigen::Vector3d terrainNormal(double x, double y) const;
  /** Conservative [min, max] of the terrain over an axis-aligned rectangle. */
  Eigen::Vector2d terrainBounds(double x0, double x1, double y0, double y1) const;
  bool hasRavine() const { return ravine_width_m_ > 0.0; }
  double ravineCenterX() const { return ravine_x_m_; }
  /** Half width of the ravine including its sloped banks. */
  double ravineHalfSpan() const { return 0.5 * ravine_width_m_ + kRavineBank_m; }

 private:
  struct Ramp {
    double at_m, rise_m, inv_length;  // 1 / length [1/m]
  };
  static constexpr double kRavineBank_m = 3.0;  // sloped bank width on each side
  static double rampSum(const std::vector<Ramp>& ramps, double u, int derivative);
  double profileX(double x, int derivative) const { return rampSum(ramps_x_, x, derivative); }
  double profileY(double y, int derivative) const { return rampSum(ramps_y_, y, derivative); }
  double ravineDepth(double x) const;
  double ravineDepthSlope(double x) const;
  Eigen::Vector2d bounds1d(double u0, double u1, bool along_x) const;

  std::vector<Ramp> ramps_x_, ramps_y_;
  double max_slope_ = 0.0;
  double ravine_x_m_ = 0.0, ravine_width_m_ = 0.0, ravine_depth_m_ = 0.0;
};

}  // namespace ins_ndt_fdie::sim
