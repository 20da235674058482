/** @brief Planar route geometry: straight legs joined by clothoid-like turns, by arc length. */
#pragma once

#include "scenario.h"

#include <Eigen/Core>

#include <vector>

namespace ins_ndt_fdie::sim {

/** The path at one arc length: position, heading (unwrapped), curvature and its slope. */
struct PathPoint {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;          ///< from east, counter-clockwise
  double curvature_1pm = 0.0;        ///< [1/m] positive turning left
  double curvature_rate_1pm2 = 0.0;  ///< [1/m^2] d curvature / ds
};

/**
 * Heading is an analytic function of arc length: constant on straights, and on each turn a
 * raised-cosine curvature ramp, a circular arc and a mirrored ramp (so curvature, hence the
 * lateral acceleration, is continuous). Position is the integral of the unit tangent,
 * tabulated every 0.5 m and completed with 5-point Gauss-Legendre, so it is exact to 1e-12 m
 * and dp/ds is exactly the tangent the IMU model differentiates.
 */
class RoutePath {
 public:
  struct TurnSpan {
    double s_start_m, s_end_m, max_abs_curvature_1pm;
  };

  /** Throws ConfigError naming route.legs[i] when legs are too short, reversed or not closed. */
  RoutePath(const RouteParams& route, const std::string& context);

  double length() const { return length_m_; }  ///< one lap [m]
  bool closed() const { return closed_; }
  /** s is wrapped into one lap for closed routes and clamped for open ones. */
  PathPoint at(double s_m) const;
  const std::vector<TurnSpan>& turns() const { return turns_; }
  /** Arc length of vertex i (turn midpoint); leg i spans [vertexS(i), vertexS(i + 1)]. */
  double vertexS(size_t i) const { return vertex_s_m_[i]; }
  size_t legCount() const { return vertex_s_m_.size() - 1; }
  /** Index of the leg containing s (within one lap). */
  size_t legAt(double s_m) const;

 private:
  struct Piece {
    double s0_m = 0.0, length_m = 0.0;
    Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
    double heading0_rad = 0.0;
    bool is_turn = false;
    double kappa_1pm = 0.0, transition_m = 0.0, arc_m = 0.0;  // turns only
    std::vector<Eigen::Vector2d> table_m;                     // offsets every kTableStep_m
  };
  static constexpr double kTableStep_m = 0.5;

  static void turnCurvature(const Piece& p, double sigma, double& heading, double& kappa,
                            double& kappa_rate);
  static Eigen::Vector2d integrateTangent(const Piece& p, double sigma0, double sigma1);
  static Piece makeTurn(double turn_rad, double radius_m, double transition_m);
  static double tangentLength(const Piece& turn, double turn_rad);
  static void tabulate(Piece& turn);
  /** Unit directions of the legs; throws ConfigError on short legs or an open loop. */
  static std::vector<Eigen::Vector2d> legDirections(const std::vector<Eigen::Vector2d>& vertices,
                                                    bool closed, const std::string& context);

  std::vector<Piece> pieces_;
  std::vector<TurnSpan> turns_;
  std::vector<double> vertex_s_m_;
  double length_m_ = 0.0;
  bool closed_ = true;
};

}  // namespace ins_ndt_fdie::sim
