/** @brief Route geometry construction and evaluation (turns with continuous curvature). */
#include "route_path.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::sim {
namespace {

std::string legName(const std::string& context, size_t i) {
  return context + ": route.legs[" + std::to_string(i) + "]";
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

void RoutePath::turnCurvature(const Piece& p, double sigma, double& heading, double& kappa,
                              double& kappa_rate) {
  const double km = p.kappa_1pm, lc = p.transition_m, la = p.arc_m;
  if (sigma < lc) {  // entry ramp: kappa = km (1 - cos(pi sigma / lc)) / 2
    const double w = M_PI / lc;
    kappa = 0.5 * km * (1.0 - std::cos(w * sigma));
    kappa_rate = 0.5 * km * w * std::sin(w * sigma);
    heading = p.heading0_rad + 0.5 * km * (sigma - std::sin(w * sigma) / w);
  } else if (sigma < lc + la) {
    kappa = km;
    kappa_rate = 0.0;
    heading = p.heading0_rad + km * (0.5 * lc + sigma - lc);
  } else {  // exit ramp, the mirror of the entry ramp
    const double u = std::min(sigma - lc - la, lc), w = M_PI / lc;
    kappa = 0.5 * km * (1.0 + std::cos(w * u));
    kappa_rate = -0.5 * km * w * std::sin(w * u);
    heading = p.heading0_rad + km * (0.5 * lc + la) + 0.5 * km * (u + std::sin(w * u) / w);
  }
}

Eigen::Vector2d RoutePath::integrateTangent(const Piece& p, double sigma0, double sigma1) {
  static const double nodes[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                  0.9061798459386640};
  static const double weights[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                    0.2369268850561891, 0.2369268850561891};
  const double half = 0.5 * (sigma1 - sigma0), mid = 0.5 * (sigma0 + sigma1);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < 5; ++k) {
    double heading = 0, kappa = 0, rate = 0;
    turnCurvature(p, mid + half * nodes[k], heading, kappa, rate);
    sum += weights[k] * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  }
  return half * sum;
}

RoutePath::Piece RoutePath::makeTurn(double turn_rad, double radius_m, double transition_m) {
  Piece p;
  p.is_turn = true;
  p.kappa_1pm = (turn_rad > 0 ? 1.0 : -1.0) / radius_m;
  // Heading change = kappa (arc + transition); a tight turn becomes two ramps, no arc.
  p.transition_m = std::min(transition_m, std::abs(turn_rad) * radius_m);
  p.transition_m = std::max(p.transition_m, 1e-3);
  p.arc_m = std::max(0.0, std::abs(turn_rad) * radius_m - p.transition_m);
  p.length_m = 2.0 * p.transition_m + p.arc_m;
  return p;
}

double RoutePath::tangentLength(const Piece& turn, double turn_rad) {
  // Integrate the turn from the origin heading east; the corner is where the outgoing
  // tangent line meets the x axis. The turn is symmetric, so both tangents are equal.
  Piece local = turn;
  local.heading0_rad = 0.0;
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  for (double sigma = 0.0; sigma < local.length_m; sigma += kTableStep_m)
    end += integrateTangent(local, sigma, std::min(sigma + kTableStep_m, local.length_m));
  return end.x() - end.y() / std::tan(turn_rad);
}

void RoutePath::tabulate(Piece& turn) {
  turn.table_m = {Eigen::Vector2d::Zero()};
  for (double sigma = kTableStep_m; sigma <= turn.length_m + kTableStep_m; sigma += kTableStep_m)
    turn.table_m.push_back(turn.table_m.back() +
                           integrateTangent(turn, sigma - kTableStep_m, sigma));
}

std::vector<Eigen::Vector2d> RoutePath::legDirections(const std::vector<Eigen::Vector2d>& v,
                                                      bool closed, const std::string& context) {
  const size_t n = v.size() - 1;
  std::vector<Eigen::Vector2d> dir(n);
  for (size_t i = 0; i < n; ++i) {
    if ((v[i + 1] - v[i]).norm() < 1.0)
      throw ConfigError(legName(context, i) + ": key 'to_m': leg shorter than 1 m");
    dir[i] = (v[i + 1] - v[i]).normalized();
  }
  if (closed && ((v[n] - v[0]).norm() > 1e-6 || std::abs(cross2(dir[n - 1], dir[0])) > 1e-9 ||
                 dir[n - 1].dot(dir[0]) < 0))
    throw ConfigError(legName(context, n - 1) +
                      ": key 'to_m': a closed route must end at start_m, arriving in the "
                      "direction of the first leg (start mid-street)");
  return dir;
}

RoutePath::RoutePath(const RouteParams& route, const std::string& context) : closed_(route.closed) {
  std::vector<Eigen::Vector2d> v = {{route.start_m[0], route.start_m[1]}};
  for (const auto& leg : route.legs) v.emplace_back(leg.to_m[0], leg.to_m[1]);
  const size_t n = route.legs.size();
  const std::vector<Eigen::Vector2d> dir = legDirections(v, closed_, context);
  std::vector<double> turn(n + 1, 0.0), tangent(n + 1, 0.0);
  std::vector<Piece> turn_piece(n + 1);
  for (size_t i = 1; i < n; ++i) {
    turn[i] = std::atan2(cross2(dir[i - 1], dir[i]), dir[i - 1].dot(dir[i]));
    if (std::abs(turn[i]) > 175.0 * M_PI / 180.0)
      throw ConfigError(legName(context, i) + ": the route reverses at this leg's start");
    if (std::abs(turn[i]) < 1e-9) continue;
    turn_piece[i] = makeTurn(turn[i], route.turn_radius_m, route.turn_transition_m);
    tangent[i] = tangentLength(turn_piece[i], turn[i]);
  }
  double s = 0.0, heading = std::atan2(dir[0].y(), dir[0].x());
  vertex_s_m_.assign(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double straight = (v[i + 1] - v[i]).norm() - tangent[i] - tangent[i + 1];
    if (straight < -1e-9)
      throw ConfigError(legName(context, i) + ": key 'to_m': leg of " +
                        std::to_string((v[i + 1] - v[i]).norm()) + " m is too short for its " +
                        "turns (they need " + std::to_string(tangent[i] + tangent[i + 1]) + " m)");
    Piece line;
    line.s0_m = s;
    line.length_m = std::max(0.0, straight);
    line.start_m = v[i] + tangent[i] * dir[i];
    line.heading0_rad = heading;
    pieces_.push_back(line);
    s += line.length_m;
    if (i + 1 < n && turn_piece[i + 1].is_turn) {
      Piece t = turn_piece[i + 1];
      t.s0_m = s;
      t.start_m = v[i + 1] - tangent[i + 1] * dir[i];
      t.heading0_rad = heading;
      tabulate(t);
      turns_.push_back({s, s + t.length_m, std::abs(t.kappa_1pm)});
      vertex_s_m_[i + 1] = s + 0.5 * t.length_m;
      pieces_.push_back(t);
      s += t.length_m;
      heading += turn[i + 1];
    } else {
      vertex_s_m_[i + 1] = s;
    }
  }
  length_m_ = s;
  vertex_s_m_[n] = s;
}

PathPoint RoutePath::at(double s_m) const {
  if (closed_) {
    s_m = std::fmod(s_m, length_m_);
    if (s_m < 0) s_m += length_m_;
  } else {
    s_m = std::clamp(s_m, 0.0, length_m_);
  }
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s_m,
                             [](double s, const Piece& p) { return s < p.s0_m; });
  const Piece& p = *std::prev(it == pieces_.begin() ? std::next(it) : it);
  const double sigma = s_m - p.s0_m;
  PathPoint out;
  if (!p.is_turn) {
    out.heading_rad = p.heading0_rad;
    out.xy_m =
        p.start_m + sigma * Eigen::Vector2d(std::cos(p.heading0_rad), std::sin(p.heading0_rad));
    return out;
  }
  turnCurvature(p, sigma, out.heading_rad, out.curvature_1pm, out.curvature_rate_1pm2);
  const size_t k = std::min(static_cast<size_t>(sigma / kTableStep_m), p.table_m.size() - 1);
  out.xy_m = p.start_m + p.table_m[k] + integrateTangent(p, k * kTableStep_m, sigma);
  return out;
}

size_t RoutePath::legAt(double s_m) const {
  if (closed_) {
    s_m = std::fmod(s_m, length_m_);
    if (s_m < 0) s_m += length_m_;
  }
  const auto it = std::upper_bound(vertex_s_m_.begin(), vertex_s_m_.end(), s_m);
  const size_t i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, it - vertex_s_m_.begin() - 1));
  return std::min(i, legCount() - 1);
}

}  // namespace ins_ndt_fdie::sim
