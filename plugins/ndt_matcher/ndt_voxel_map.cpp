/** @brief NdtVoxelMap: exact per-scan voxel sums, sliding-window add/remove, cached Gaussians. */
#include "ndt_voxel_map.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

constexpr double kQuantaPerMeter = 65536.0;  // 2^16: 15 um steps, far below LiDAR noise
// The (i, j) of VoxelSums::sum_squares: xx xy xz yy yz zz.
constexpr int kSumPairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
// A voxel whose largest eigenvalue is below (1 um)^2 holds one repeated point: no shape.
constexpr double kDegenerateEigenvalueM2 = 1e-12;

struct Offset {
  int dx, dy, dz;
};
constexpr Offset kOffsets7[7] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                 {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

std::array<Offset, 27> makeOffsets27() {
  std::array<Offset, 27> offsets{};
  offsets[0] = {0, 0, 0};
  int n = 1;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0) offsets[n++] = {dx, dy, dz};
  return offsets;
}
const std::array<Offset, 27> kOffsets27 = makeOffsets27();

// Key arithmetic: a neighbour's key is the key plus a constant while no axis wraps.
constexpr int64_t keyDelta(const Offset& o) {
  return o.dx * (int64_t{1} << 42) + o.dy * (int64_t{1} << 21) + o.dz;
}

/** Unique over all maps: a new map at a freed one's address never repeats its version. */
uint64_t nextMapVersion() {
  static std::atomic<uint64_t> counter{0};
  return ++counter;
}

}  // namespace

void VoxelSums::add(const VoxelSums& other, int sign) {
  count += sign * other.count;
  for (int i = 0; i < 3; ++i) sum[i] += sign * other.sum[i];
  for (int i = 0; i < 6; ++i) sum_squares[i] += sign * other.sum_squares[i];
}

NeighbourMode neighbourModeFromName(const std::string& name) {
  if (name == "direct1") return NeighbourMode::kDirect1;
  if (name == "direct27") return NeighbourMode::kDirect27;
  return NeighbourMode::kDirect7;
}

NdtVoxelMap::NdtVoxelMap(const NdtVoxelMapParams& params)
    : params_(params), inverse_resolution_(1.0 / params.resolution_m) {}

void NdtVoxelMap::clear() {
  version_ = nextMapVersion();
  index_.clear();
  voxels_.clear();
  dirty_voxels_.clear();
  scans_.clear();
  empty_voxels_ = usable_voxels_ = skipped_points_ = 0;
}

size_t NdtVoxelMap::addScan(const PointCloudXYZ& points_sensor,
                            const Eigen::Isometry3d& sensor_to_map) {
  scans_.emplace_back();
  aggregateScan(points_sensor, sensor_to_map, &scans_.back());
  return addContribution();
}

bool NdtVoxelMap::canCoarsen(const NdtVoxelMap& finer) const {
  const double ratio = resolution() / finer.resolution();
  const double fine_edge_quanta = finer.resolution() * kQuantaPerMeter;
  return ratio >= 1.0 && std::abs(ratio - std::round(ratio)) < 1e-9 &&
         std::abs(fine_edge_quanta - std::round(fine_edge_quanta)) < 1e-6;
}

size_t NdtVoxelMap::addNewestScanOf(const NdtVoxelMap& finer) {
  if (!canCoarsen(finer) || finer.scans_.empty()) {
    throw std::invalid_argument("NdtVoxelMap::addNewestScanOf: not a finer map with a scan");
  }
  scans_.emplace_back();
  coarsenContribution(finer.scans_.back(), finer.resolution(), &scans_.back());
  skipped_points_ += finer.scans_.back().skipped_points;
  return addContribution();
}

void NdtVoxelMap::coarsenContribution(const ScanContribution& fine, double fine_resolution_m,
                                      ScanContribution* scan) {
  const int64_t ratio = std::llround(params_.resolution_m / fine_resolution_m);
  const int64_t fine_edge_quanta = std::llround(fine_resolution_m * kQuantaPerMeter);
  scratch_index_.clear();
  scratch_index_.reserve(fine.keys.size() / 2 + 16);
  auto floorDiv = [ratio](int64_t a) { return a >= 0 ? a / ratio : -((-a + ratio - 1) / ratio); };
  for (size_t k = 0; k < fine.keys.size(); ++k) {
    const VoxelCoord c = unpackVoxelKey(fine.keys[k]);
    const int64_t fine_coord[3] = {c.x, c.y, c.z};
    int64_t coarse[3], o[3];  // o: the fine corner in quanta from the coarse corner
    for (int axis = 0; axis < 3; ++axis) {
      coarse[axis] = floorDiv(fine_coord[axis]);
      o[axis] = (fine_coord[axis] - coarse[axis] * ratio) * fine_edge_quanta;
    }
    uint64_t key = 0;
    if (!packVoxelKey(coarse[0], coarse[1], coarse[2], &key)) continue;  // in range if fine is
    // Sums of q + o from those of q: n, s + n o, S + o s^T + s o^T + n o o^T.
    const VoxelSums& f = fine.sums[k];
    VoxelSums& sums = sumsOfKey(key, scan);
    sums.count += f.count;
    for (int axis = 0; axis < 3; ++axis) sums.sum[axis] += f.sum[axis] + f.count * o[axis];
    for (int p = 0; p < 6; ++p) {
      const int i = kSumPairs[p][0], j = kSumPairs[p][1];
      sums.sum_squares[p] +=
          f.sum_squares[p] + o[i] * f.sum[j] + o[j] * f.sum[i] + f.count * o[i] * o[j];
    }
  }
}

size_t NdtVoxelMap::addContribution() {
  version_ = nextMapVersion();
  applyContribution(scans_.back(), +1);
  size_t inserted = 0;
  for (const VoxelSums& sums : scans_.back().sums) inserted += sums.count;
  if (params_.window_scans > 0 && scans_.size() > static_cast<size_t>(params_.window_scans)) {
    applyContribution(scans_.front(), -1);
    scans_.pop_front();
  }
  updateDirtyGaussians();
  compactIfSparse();
  return inserted;
}

bool NdtVoxelMap::removeOldestScan() {
  if (scans_.empty()) return false;
  version_ = nextMapVersion();
  applyContribution(scans_.front(), -1);
  scans_.pop_front();
  updateDirtyGaussians();
  compactIfSparse();
  return true;
}

void NdtVoxelMap::aggregateScan(const PointCloudXYZ& points_sensor,
                                const Eigen::Isometry3d& sensor_to_map, ScanContribution* scan) {
  scratch_index_.clear();
  scratch_index_.reserve(points_sensor.size() / 4 + 16);
  const double resolution = params_.resolution_m;
  for (const Eigen::Vector3f& point : points_sensor) {
    const Eigen::Vector3d p = sensor_to_map * point.cast<double>();
    int64_t coord[3];
    uint64_t key = 0;
    if (!voxelCoordOf(p, inverse_resolution_, coord) ||
        !packVoxelKey(coord[0], coord[1], coord[2], &key)) {
      ++skipped_points_;
      ++scan->skipped_points;
      continue;
    }
    int64_t q[3];
    for (int axis = 0; axis < 3; ++axis) {
      q[axis] = std::llround((p[axis] - coord[axis] * resolution) * kQuantaPerMeter);
    }
    VoxelSums& sums = sumsOfKey(key, scan);
    ++sums.count;
    for (int axis = 0; axis < 3; ++axis) sums.sum[axis] += q[axis];
    sums.sum_squares[0] += q[0] * q[0];
    sums.sum_squares[1] += q[0] * q[1];
    sums.sum_squares[2] += q[0] * q[2];
    sums.sum_squares[3] += q[1] * q[1];
    sums.sum_squares[4] += q[1] * q[2];
    sums.sum_squares[5] += q[2] * q[2];
  }
}

VoxelSums& NdtVoxelMap::sumsOfKey(uint64_t key, ScanContribution* scan) {
  bool inserted = false;
  const int32_t slot =
      scratch_index_.findOrInsert(key, static_cast<int32_t>(scan->keys.size()), &inserted);
  if (inserted) {
    scan->keys.push_back(key);
    scan->sums.emplace_back();
  }
  return scan->sums[slot];
}

void NdtVoxelMap::applyContribution(const ScanContribution& scan, int sign) {
  for (size_t k = 0; k < scan.keys.size(); ++k) {
    bool inserted = false;
    const int32_t index =
        index_.findOrInsert(scan.keys[k], static_cast<int32_t>(voxels_.size()), &inserted);
    if (inserted) {
      voxels_.emplace_back();
      voxels_.back().key = scan.keys[k];
    } else if (voxels_[index].sums.count == 0) {
      --empty_voxels_;  // an emptied voxel is filled again
    }
    Voxel& voxel = voxels_[index];
    voxel.sums.add(scan.sums[k], sign);
    if (voxel.sums.count == 0) ++empty_voxels_;
    markDirty(index);
  }
}

void NdtVoxelMap::markDirty(int32_t voxel_index) {
  Voxel& voxel = voxels_[voxel_index];
  if (voxel.dirty) return;
  voxel.dirty = true;
  dirty_voxels_.push_back(voxel_index);
}

void NdtVoxelMap::updateDirtyGaussians() {
  for (int32_t index : dirty_voxels_) {
    Voxel& voxel = voxels_[index];
    const bool was_usable = voxel.usable;
    updateGaussian(&voxel);
    voxel.dirty = false;
    usable_voxels_ += static_cast<size_t>(voxel.usable) - static_cast<size_t>(was_usable);
  }
  dirty_voxels_.clear();
}

void NdtVoxelMap::updateGaussian(Voxel* voxel) {
  const VoxelSums& s = voxel->sums;
  voxel->usable = false;
  voxel->gaussian = VoxelGaussian();
  voxel->covariance_m2.setZero();
  if (s.count < params_.min_points_per_voxel) return;
  const double n = static_cast<double>(s.count);
  // n * sum(q q^T) - sum(q) sum(q)^T is computed exactly in 128 bits, then scaled once.
  const double scale = 1.0 / (n * (n - 1.0) * kQuantaPerMeter * kQuantaPerMeter);
  Eigen::Matrix3d covariance;
  for (int k = 0; k < 6; ++k) {
    const int i = kSumPairs[k][0], j = kSumPairs[k][1];
    const __int128 numerator = static_cast<__int128>(s.count) * s.sum_squares[k] -
                               static_cast<__int128>(s.sum[i]) * s.sum[j];
    covariance(i, j) = covariance(j, i) = static_cast<double>(numerator) * scale;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  if (!(eigenvalues(2) > kDegenerateEigenvalueM2)) return;
  // Clamping keeps planar voxels (one tiny eigenvalue) from producing an exploding inverse.
  const double floor_m2 = params_.min_eigenvalue_ratio * eigenvalues(2);
  for (int i = 0; i < 3; ++i) eigenvalues(i) = std::max(eigenvalues(i), floor_m2);
  const Eigen::Matrix3d& vectors = solver.eigenvectors();
  voxel->covariance_m2 = vectors * eigenvalues.asDiagonal() * vectors.transpose();
  voxel->gaussian.inverse_covariance =
      vectors * eigenvalues.cwiseInverse().asDiagonal() * vectors.transpose();
  const VoxelCoord c = unpackVoxelKey(voxel->key);
  const Eigen::Vector3d corner = Eigen::Vector3d(c.x, c.y, c.z) * params_.resolution_m;
  const Eigen::Vector3d sum(s.sum[0], s.sum[1], s.sum[2]);
  voxel->gaussian.mean_m = corner + sum / (n * kQuantaPerMeter);
  voxel->usable = true;
}

void NdtVoxelMap::compactIfSparse() {
  // Emptied voxels stay in place (no erase in the hash); drop them once they are the majority.
  if (empty_voxels_ < 1024 || empty_voxels_ * 2 < voxels_.size()) return;
  std::vector<Voxel> kept;
  kept.reserve(voxels_.size() - empty_voxels_);
  for (Voxel& voxel : voxels_) {
    if (voxel.sums.count != 0) kept.push_back(voxel);
  }
  voxels_.swap(kept);
  index_.clear();
  index_.reserve(voxels_.size());
  for (size_t i = 0; i < voxels_.size(); ++i) {
    bool inserted = false;
    index_.findOrInsert(voxels_[i].key, static_cast<int32_t>(i), &inserted);
  }
  empty_voxels_ = 0;
}

bool NdtVoxelMap::keyOf(const Eigen::Vector3d& point_map, uint64_t* key) const {
  int64_t coord[3];
  if (!voxelCoordOf(point_map, inverse_resolution_, coord)) return false;
  // One voxel of margin on each axis lets every neighbour key be computed by addition.
  for (int axis = 0; axis < 3; ++axis) {
    if (coord[axis] <= -kVoxelCoordLimit || coord[axis] >= kVoxelCoordLimit - 1) return false;
  }
  return packVoxelKey(coord[0], coord[1], coord[2], key);
}

int NdtVoxelMap::neighboursOfKey(uint64_t key, NeighbourMode mode,
                                 const VoxelGaussian* out[27]) const {
  const Offset* offsets = mode == NeighbourMode::kDirect27 ? kOffsets27.data() : kOffsets7;
  const int offset_count = static_cast<int>(mode);
  int found = 0;
  for (int i = 0; i < offset_count; ++i) {
    const int32_t index = index_.find(key + keyDelta(offsets[i]));
    if (index == VoxelHashIndex::kNotFound) continue;
    const Voxel& voxel = voxels_[index];
    if (voxel.usable) out[found++] = &voxel.gaussian;
  }
  return found;
}

std::vector<VoxelSnapshot> NdtVoxelMap::snapshot() const {
  std::vector<VoxelSnapshot> result;
  result.reserve(voxelCount());
  for (const Voxel& voxel : voxels_) {
    if (voxel.sums.count == 0) continue;
    result.push_back({voxel.key, voxel.sums, voxel.usable, voxel.gaussian, voxel.covariance_m2});
  }
  std::sort(result.begin(), result.end(),
            [](const VoxelSnapshot& a, const VoxelSnapshot& b) { return a.key < b.key; });
  return result;
}

}  // namespace ins_ndt_fdie
