/** @brief NDT matcher test helpers: synthetic scenes (ground, walls, a box and poles, with noise)
 * and a numeric check of analytic score derivatives. */
#pragma once

#include <voxel_hash.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace test_scenes {

/**
 * Central differences of score(delta) (delta: 6-D pose increment) against the analytic
 * gradient and Hessian: |numeric - analytic| below 1e-6 (gradient) and 1e-5 (Hessian) of the
 * analytic norm. h_gradient, h_hessian: the steps (small where points lie far away).
 */
template <class Score>
void expectDerivativesMatchNumeric(const Score& score, const Eigen::Matrix<double, 6, 1>& gradient,
                                   const Eigen::Matrix<double, 6, 6>& hessian, double h_gradient,
                                   double h_hessian) {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  Vector6 numeric_gradient;
  Eigen::Matrix<double, 6, 6> numeric_hessian;
  const double h = h_hessian;
  for (int i = 0; i < 6; ++i) {
    const Vector6 gi = Vector6::Unit(i) * h_gradient, ei = Vector6::Unit(i) * h;
    numeric_gradient(i) = (score(gi) - score(-gi)) / (2 * h_gradient);
    for (int j = 0; j < 6; ++j) {
      const Vector6 ej = Vector6::Unit(j) * h;
      numeric_hessian(i, j) =
          (score(ei + ej) - score(ei - ej) - score(-ei + ej) + score(-ei - ej)) / (4 * h * h);
    }
  }
  EXPECT_LT((numeric_gradient - gradient).norm(), 1e-6 * gradient.norm());
  EXPECT_LT((numeric_hessian - hessian).norm(), 1e-5 * hessian.norm());
}

/** Samples surfaces uniformly with Gaussian noise; a seed gives an independent sampling. */
class SurfaceSampler {
 public:
  SurfaceSampler(uint32_t seed, double noise_m) : rng_(seed), noise_(0.0, noise_m) {}

  /** Rectangle corner + s * u + t * v, s, t in [0, 1], `density` points per m^2. */
  void rectangle(const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                 double density, PointCloudXYZ* out) {
    const int n = static_cast<int>(u.cross(v).norm() * density);
    for (int i = 0; i < n; ++i) add(corner + uniform_(rng_) * u + uniform_(rng_) * v, out);
  }

  /** Vertical cylinder (a pole) of `radius` from z0 to z0 + height. */
  void pole(double x, double y, double z0, double radius, double height, double density,
            PointCloudXYZ* out) {
    const int n = static_cast<int>(2.0 * M_PI * radius * height * density);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * uniform_(rng_);
      add({x + radius * std::cos(a), y + radius * std::sin(a), z0 + height * uniform_(rng_)}, out);
    }
  }

  /** Points in a ball (a compact cluster). */
  void blob(const Eigen::Vector3d& center, double radius, int n, PointCloudXYZ* out) {
    for (int i = 0; i < n;) {
      const Eigen::Vector3d d(2 * uniform_(rng_) - 1, 2 * uniform_(rng_) - 1,
                              2 * uniform_(rng_) - 1);
      if (d.norm() > 1.0) continue;
      out->push_back((center + radius * d).cast<float>());
      ++i;
    }
  }

 private:
  void add(const Eigen::Vector3d& p, PointCloudXYZ* out) {
    out->push_back((p + Eigen::Vector3d(noise_(rng_), noise_(rng_), noise_(rng_))).cast<float>());
  }
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> noise_;
};

/**
 * An asymmetric yard constraining all six DoF: ground (z, roll, pitch), three walls facing
 * x and y, a box and four poles. ~15k points; `scale` multiplies the densities.
 */
inline PointCloudXYZ makeYard(uint32_t seed, double scale = 1.0, double noise_m = 0.01) {
  SurfaceSampler s(seed, noise_m);
  PointCloudXYZ pts;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  s.rectangle({-16, -16, 0}, 32 * ex, 32 * ey, 12 * scale, &pts);  // ground
  s.rectangle({12, -8, 0}, 18 * ey, 4 * ez, 10 * scale, &pts);     // wall facing -x
  s.rectangle({-15, -10, 0}, 23 * ex, 3 * ez, 10 * scale, &pts);   // wall facing +y
  s.rectangle({-14, 0, 0}, 12 * ey, 5 * ez, 10 * scale, &pts);     // wall facing +x
  s.rectangle({4, 5, 0}, 2 * ex, 2 * ez, 10 * scale, &pts);        // box: 2 x 3 x 2 m
  s.rectangle({4, 8, 0}, 2 * ex, 2 * ez, 10 * scale, &pts);
  s.rectangle({4, 5, 0}, 3 * ey, 2 * ez, 10 * scale, &pts);
  s.rectangle({6, 5, 0}, 3 * ey, 2 * ez, 10 * scale, &pts);
  s.rectangle({4, 5, 2}, 2 * ex, 3 * ey, 10 * scale, &pts);
  for (const auto& xy : {Eigen::Vector2d(3, -4), Eigen::Vector2d(-6, 5), Eigen::Vector2d(8, -2),
                         Eigen::Vector2d(-9, -6)}) {
    s.pole(xy.x(), xy.y(), 0.0, 0.2, 5.0, 15 * scale, &pts);
  }
  return pts;
}

inline PointCloudXYZ transformed(const PointCloudXYZ& points, const Eigen::Isometry3d& t) {
  PointCloudXYZ out;
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points) out.push_back((t * p.cast<double>()).cast<float>());
  return out;
}

inline Eigen::Isometry3d makePose(double x, double y, double z, double roll_deg, double pitch_deg,
                                  double yaw_deg) {
  const double k = M_PI / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw_deg * k, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * k, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * k, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();  // eq. 17: R = Rz Ry Rx
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

inline double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.inverse() * b).translation().norm();
}
inline double rotationErrorDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd((a.inverse() * b).linear()).angle() * 180.0 / M_PI;
}

/** A Params visitor that checks every default lies in its declared range, keys unique. */
struct RangeCheckVisitor {
  std::set<std::string> keys;
  std::vector<std::string> errors;
  void key(const std::string& k) {
    if (!keys.insert(k).second) errors.push_back("duplicate key " + k);
  }
  void number(const std::string& k, double& v, double lo, double hi) {
    key(k);
    if (!(v >= lo && v <= hi)) errors.push_back(k + " out of range");
  }
  void integer(const std::string& k, int& v, int lo, int hi) {
    key(k);
    if (v < lo || v > hi) errors.push_back(k + " out of range");
  }
  void boolean(const std::string& k, bool&) { key(k); }
  void text(const std::string& k, std::string&) { key(k); }
  void choice(const std::string& k, std::string& v, const std::vector<std::string>& allowed) {
    key(k);
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == v;
    if (!ok) errors.push_back(k + " not an allowed choice");
  }
  void vector(const std::string& k, std::vector<double>& v, size_t n) {
    key(k);
    if (v.size() != n) errors.push_back(k + " has the wrong length");
  }
};

}  // namespace test_scenes
}  // namespace ins_ndt_fdie
