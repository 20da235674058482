/** @brief voxelDownsample: one hash pass accumulating per-voxel sums, then the centroids. */
#include "voxel_filter.h"

namespace ins_ndt_fdie {

PointCloudXYZ voxelDownsample(const PointCloudXYZ& points, double leaf_m) {
  const double inverse_leaf = 1.0 / leaf_m;
  VoxelHashIndex index;
  index.reserve(points.size() / 2 + 16);
  std::vector<Eigen::Vector3d> sums;  // relative to each voxel's corner
  std::vector<Eigen::Vector3d> corners;
  std::vector<int> counts;
  for (const Eigen::Vector3f& point : points) {
    const Eigen::Vector3d p = point.cast<double>();
    int64_t c[3];
    uint64_t key = 0;
    if (!point.allFinite() || !voxelCoordOf(p, inverse_leaf, c) ||
        !packVoxelKey(c[0], c[1], c[2], &key)) {
      continue;
    }
    bool inserted = false;
    const int voxel = index.findOrInsert(key, static_cast<int>(sums.size()), &inserted);
    if (inserted) {
      corners.emplace_back(c[0] * leaf_m, c[1] * leaf_m, c[2] * leaf_m);
      sums.emplace_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    sums[voxel] += p - corners[voxel];
    ++counts[voxel];
  }
  PointCloudXYZ result;
  result.reserve(sums.size());
  for (size_t v = 0; v < sums.size(); ++v) {
    result.push_back((corners[v] + sums[v] / counts[v]).cast<float>());
  }
  return result;
}

}  // namespace ins_ndt_fdie
