/** @brief Degenerate translation directions from the matched surfaces (geometric_degeneracy.h). */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "geometric_degeneracy.h"

#include <Eigen/Eigenvalues>

#include <cstdio>
#include <unordered_map>

namespace ins_ndt_fdie {

double voxelPlanarity(const Eigen::Matrix3d& inverse_covariance, Eigen::Vector3d* normal) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(inverse_covariance);
  // Precisions mu1 <= mu2 <= mu3 are the inverse variances lambda3 >= lambda2 >= lambda1.
  const Eigen::Vector3d mu = eigen.eigenvalues();
  *normal = eigen.eigenvectors().col(2);
  if (!(mu(0) > 0.0) || !mu.allFinite()) return 0.0;
  return std::clamp(mu(0) / mu(1) - mu(0) / mu(2), 0.0, 1.0);
}

GeometricDegeneracy geometricDegeneracy(const NdtVoxelMap& map, const PointCloudXYZ& points_sensor,
                                        const Eigen::Isometry3d& sensor_in_map,
                                        const Eigen::Matrix3d& vehicle_in_map,
                                        const GeometricDegeneracyParams& params) {
  GeometricDegeneracy out;
  // A voxel's planarity-weighted normal outer product, once per voxel.
  std::unordered_map<const VoxelGaussian*, Eigen::Matrix3d> per_voxel;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  const VoxelGaussian* own[27];
  for (const Eigen::Vector3f& p : points_sensor) {
    const Eigen::Vector3d point_map = sensor_in_map * p.cast<double>();
    if (!point_map.allFinite() || map.neighbours(point_map, NeighbourMode::kDirect1, own) == 0)
      continue;
    auto [it, inserted] = per_voxel.try_emplace(own[0]);
    if (inserted) {
      Eigen::Vector3d normal;
      const double planarity = voxelPlanarity(own[0]->inverse_covariance, &normal);
      it->second = planarity * normal * normal.transpose();
    }
    information += it->second;
    ++out.matched_points;
  }
  if (out.matched_points == 0) return out;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(information.topLeftCorner<2, 2>());
  if (eigen.info() != Eigen::Success) return out;
  out.computed = true;
  out.facing_points = eigen.eigenvalues();
  out.directions_map.setZero();
  out.directions_map.topRows<2>() = eigen.eigenvectors();
  out.directions_vehicle = vehicle_in_map.transpose() * out.directions_map;
  out.vertical_facing_points = information(2, 2);
  while (out.degenerate_directions < 2 &&
         out.facing_points(out.degenerate_directions) < params.min_facing_points)
    ++out.degenerate_directions;
  return out;
}

Matrix6d inflatedAlongDegenerateDirections(const Matrix6d& covariance,
                                           const GeometricDegeneracy& degeneracy,
                                           double degenerate_std_m) {
  Matrix6d inflated = covariance;
  for (int i = 0; i < degeneracy.degenerate_directions; ++i) {
    const Eigen::Vector3d d = degeneracy.directions_map.col(i);
    inflated.topLeftCorner<3, 3>() += degenerate_std_m * degenerate_std_m * d * d.transpose();
  }
  return inflated;
}

std::string describe(const GeometricDegeneracy& d) {
  if (!d.computed) return "geometry: not computed";
  const Eigen::Vector2d& f = d.facing_points;
  const Eigen::Vector3d w = d.directions_vehicle.col(0);
  char text[200];
  std::snprintf(text, sizeof(text),
                "geometry: facing %.1f %.1f up %.1f of %d points, weakest (%.2f %.2f %.2f) "
                "vehicle, %d degenerate",
                f(0), f(1), d.vertical_facing_points, d.matched_points, w(0), w(1), w(2),
                d.degenerate_directions);
  return text;
}

}  // namespace ins_ndt_fdie
