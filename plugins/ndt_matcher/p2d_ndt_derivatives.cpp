/** @brief P2D-NDT score (eq. 18), analytic gradient and Hessian, summed in fixed point chunks. */
#include "p2d_ndt.h"
#include "p2d_ndt_detail.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

using detail::NdtNeighbourCache;
namespace {

// Fixed chunks make the summation order independent of the thread count (bitwise results).
constexpr int kChunkPoints = 256;
// A voxel term with d2/2 m beyond this is < exp(-25) = 1.4e-11 of one point: skipped.
constexpr double kMaxExponent = 25.0;

struct alignas(64) ChunkSums {  // one cache line apart: no false sharing between threads
  Matrix6d hessian = Matrix6d::Zero();
  Vector6d gradient = Vector6d::Zero();
  double score = 0.0;
  double best_likelihood_sum = 0.0;
  int matched_points = 0;
  double full_best_likelihood_sum = 0.0;  // of the points constrained in 3D
  int full_matched_points = 0;
};

inline Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d k;
  k << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  return k;
}

/** A symmetric 3x3 matrix by its upper triangle. */
struct Symmetric3 {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  double operator()(int i, int j) const {
    const double m[3][3] = {{xx, xy, xz}, {xy, yy, yz}, {xz, yz, zz}};
    return m[i][j];
  }
};

/**
 * Adds J^T M J + Z(s) to the upper triangle of `h`, J = [I, -K], K = [r]x:
 * blocks M, -M K and -K M K + Z(s), Z(s) = 1/2 (r s^T + s r^T) - (s.r) I. Written out because
 * it runs once per point and Eigen's 3x3 products were not inlined.
 */
inline void addPointHessian(const Eigen::Vector3d& r, const Symmetric3& m, const Eigen::Vector3d& s,
                            Matrix6d* h) {
  const double rx = r.x(), ry = r.y(), rz = r.z();
  double b[3][3];  // B = M K; column j of K is r x e_j
  for (int i = 0; i < 3; ++i) {
    b[i][0] = m(i, 1) * rz - m(i, 2) * ry;
    b[i][1] = m(i, 2) * rx - m(i, 0) * rz;
    b[i][2] = m(i, 0) * ry - m(i, 1) * rx;
  }
  const double sr = s.dot(r);
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) (*h)(i, j) += m(i, j);
    for (int j = 0; j < 3; ++j) (*h)(i, 3 + j) -= b[i][j];
  }
  for (int j = 0; j < 3; ++j) {
    const double kb[3] = {-rz * b[1][j] + ry * b[2][j], rz * b[0][j] - rx * b[2][j],
                          -ry * b[0][j] + rx * b[1][j]};  // (K B) column j
    for (int i = 0; i <= j; ++i) {
      (*h)(3 + i, 3 + j) += -kb[i] + 0.5 * (r[i] * s[j] + s[i] * r[j]) - (i == j ? sr : 0.0);
    }
  }
}

/**
 * The derivatives of one point summed over its voxels. With x = y - mean, a = C x,
 * m = x.a, e = exp(-d2/2 m), w = d1 d2 e and the point Jacobian J = [I, -[r]x] of the
 * increment chart (r = y - center), Magnusson's eq. 6.12-6.13 become
 *   score    += -d1 e
 *   gradient += w J^T a                      = [s; r x s],       s = sum_voxels w a
 *   Hessian  += w J^T (C - d2 a a^T) J + Z   = J^T M J + Z(s),   M = sum_voxels w (C - d2 a a^T)
 * where Z(s) (rotation block only) = 1/2 (r s^T + s r^T) - (s.r) I is s^T d2y/dw_i dw_j from
 * the second-order term 1/2 w x (w x r) of exp(w). J is shared by the voxels of a point, so
 * the 6x6 work is paid once per point, not once per voxel. Only the upper triangle is summed.
 */
/**
 * A height-only point (HeightOnly) uses C' = C_zz e_z e_z^T instead of C: only its vertical
 * residual counts, weighted by the voxel's conditional precision of z given x and y.
 */
template <bool HeightOnly>
inline void addPoint(const Eigen::Vector3d& y, const Eigen::Vector3d& r,
                     const VoxelGaussian* const* voxels, int voxel_count,
                     const NdtScoreConstants& k, bool with_hessian, bool gauss_newton,
                     ChunkSums* sums) {
  // Gauss-Newton (IRLS) keeps w J^T C J only: drops -d2 a a^T and Z(s), the terms that make
  // the Hessian indefinite for points in a Gaussian's tails (see P2dNdtParams::hessian).
  const double wd2_scale = gauss_newton ? 0.0 : 1.0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Symmetric3 m;
  double best_term = 0.0;
  for (int j = 0; j < voxel_count; ++j) {
    const Eigen::Matrix3d& c = voxels[j]->inverse_covariance;
    const Eigen::Vector3d x = y - voxels[j]->mean_m;
    Eigen::Vector3d a;
    if constexpr (HeightOnly) {
      a = Eigen::Vector3d(0.0, 0.0, c(2, 2) * x.z());
    } else {
      a = c * x;
    }
    const double exponent = 0.5 * k.d2 * x.dot(a);
    if (exponent > kMaxExponent) continue;
    const double e = std::exp(-exponent);
    const double term = -k.d1 * e;
    sums->score += term;
    best_term = std::max(best_term, term);
    const double w = k.d1 * k.d2 * e;
    s += w * a;
    if (!with_hessian) continue;
    const double wd2 = w * k.d2 * wd2_scale;
    if constexpr (HeightOnly) {
      m.zz += w * c(2, 2) - wd2 * a.z() * a.z();
      continue;
    }
    m.xx += w * c(0, 0) - wd2 * a.x() * a.x();
    m.xy += w * c(0, 1) - wd2 * a.x() * a.y();
    m.xz += w * c(0, 2) - wd2 * a.x() * a.z();
    m.yy += w * c(1, 1) - wd2 * a.y() * a.y();
    m.yz += w * c(1, 2) - wd2 * a.y() * a.z();
    m.zz += w * c(2, 2) - wd2 * a.z() * a.z();
  }
  ++sums->matched_points;
  sums->best_likelihood_sum += best_term;
  if constexpr (!HeightOnly) {
    ++sums->full_matched_points;
    sums->full_best_likelihood_sum += best_term;
  }
  sums->gradient.head<3>() += s;
  sums->gradient.tail<3>() += r.cross(s);
  if (with_hessian)
    addPointHessian(r, m, gauss_newton ? Eigen::Vector3d::Zero() : s, &sums->hessian);
}

}  // namespace

NdtScoreConstants NdtScoreConstants::make(double outlier_ratio, double resolution_m) {
  // Gaussian + uniform mixture fitted by a Gaussian (Magnusson 2009, eq. 6.8), as in PCL.
  const double c1 = 10.0 * (1.0 - outlier_ratio);
  const double c2 = outlier_ratio / std::pow(resolution_m, 3);
  const double d3 = -std::log(c2);
  NdtScoreConstants k;
  k.d1 = -std::log(c1 + c2) - d3;
  k.d2 = -2.0 * std::log((-std::log(c1 * std::exp(-0.5) + c2) - d3) / k.d1);
  return k;
}

Eigen::Isometry3d applyIncrement(const Eigen::Isometry3d& pose, const Vector6d& delta,
                                 const Eigen::Vector3d& center) {
  const Eigen::Vector3d w = delta.tail<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d rotation = angle > 1e-12
                                       ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                       : Eigen::Matrix3d(Eigen::Matrix3d::Identity() + skew(w));
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = rotation * pose.linear();
  result.translation() = rotation * (pose.translation() - center) + center + delta.head<3>();
  return result;
}

void detail::NdtNeighbourCache::reset(const NdtVoxelMap* for_map, NeighbourMode for_mode) {
  map = for_map;
  map_version = for_map ? for_map->version() : 0;
  mode = for_mode;
  index.clear();
  voxels.clear();
  list_begin.assign(1, 0);
}

bool detail::NdtNeighbourCache::isFor(const NdtVoxelMap& m, NeighbourMode for_mode) const {
  return map == &m && map_version == m.version() && mode == for_mode;
}

void detail::NdtNeighbourCache::lookUp(const PointCloudXYZ& points, const Eigen::Isometry3d& pose,
                                       std::vector<int32_t>* list_of_point) {
  list_of_point->assign(points.size(), -1);
  const Eigen::Matrix3d rotation = pose.linear();
  const Eigen::Vector3d translation = pose.translation();
  const VoxelGaussian* near[27];
  uint64_t last_key = ~0ull;  // points come grouped by voxel: most repeat the last key
  int32_t last_list = -1;
  for (size_t i = 0; i < points.size(); ++i) {
    uint64_t key = 0;
    if (!map->keyOf(rotation * points[i].cast<double>() + translation, &key)) continue;
    if (key != last_key) {
      last_key = key;
      bool inserted = false;
      last_list = index.findOrInsert(key, static_cast<int32_t>(list_begin.size()) - 1, &inserted);
      if (inserted) {  // first time this alignment: the map's 1/7/27 probes, then kept
        const int found = map->neighboursOfKey(key, mode, near);
        voxels.insert(voxels.end(), near, near + found);
        list_begin.push_back(static_cast<int32_t>(voxels.size()));
      }
      if (list_begin[last_list + 1] == list_begin[last_list]) last_list = -1;  // no neighbour
    }
    (*list_of_point)[i] = last_list;
  }
}

namespace {

struct SumInputs {
  const PointCloudXYZ* points;
  const std::vector<uint8_t>* height_only;  // per point, or empty
  const NdtNeighbourCache* cache;
  const std::vector<int32_t>* list_of_point;
  NdtScoreConstants constants;
  ChunkPool* pool;  // nullptr: one thread
  bool gauss_newton;
};

/** Adds point i's terms over the voxels of neighbour list `list` (-1: none). */
inline void sumPoint(const SumInputs& in, int i, int32_t list, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& translation, const Eigen::Vector3d& center,
                     bool with_hessian, ChunkSums* sums) {
  if (list < 0) return;
  const std::vector<int32_t>& list_begin = in.cache->list_begin;
  const VoxelGaussian* const* voxels = &in.cache->voxels[list_begin[list]];
  const int count = list_begin[list + 1] - list_begin[list];
  const Eigen::Vector3d y = rotation * (*in.points)[i].cast<double>() + translation;
  if (!in.height_only->empty() && (*in.height_only)[i]) {
    addPoint<true>(y, y - center, voxels, count, in.constants, with_hessian, in.gauss_newton, sums);
  } else {
    addPoint<false>(y, y - center, voxels, count, in.constants, with_hessian, in.gauss_newton,
                    sums);
  }
}

/** Sums one chunk of points over their neighbour lists. */
void sumChunk(const SumInputs& in, int chunk, const Eigen::Isometry3d& pose,
              const Eigen::Vector3d& center, bool with_hessian, ChunkSums* sums) {
  const int begin = chunk * kChunkPoints;
  const int end = std::min(static_cast<int>(in.points->size()), begin + kChunkPoints);
  const Eigen::Matrix3d rotation = pose.linear();
  const Eigen::Vector3d translation = pose.translation();
  for (int i = begin; i < end; ++i) {
    sumPoint(in, i, (*in.list_of_point)[i], rotation, translation, center, with_hessian, sums);
  }
}

NdtDerivatives sumDerivatives(const SumInputs& in, const Eigen::Isometry3d& pose,
                              const Eigen::Vector3d& center, bool with_hessian) {
  const int chunk_count = (static_cast<int>(in.points->size()) + kChunkPoints - 1) / kChunkPoints;
  std::vector<ChunkSums> chunks(chunk_count);
  const auto sum = [&](int chunk) {
    sumChunk(in, chunk, pose, center, with_hessian, &chunks[chunk]);
  };
  // Any thread may sum any chunk: each chunk is summed alone and chunks are added in order.
  if (in.pool) {
    in.pool->run(chunk_count, sum);
  } else {
    for (int chunk = 0; chunk < chunk_count; ++chunk) sum(chunk);
  }
  NdtDerivatives total;
  for (const ChunkSums& sums : chunks) {  // chunk order: independent of the thread count
    total.score += sums.score;
    total.gradient += sums.gradient;
    if (with_hessian) total.hessian += sums.hessian;  // upper triangles
    total.best_likelihood_sum += sums.best_likelihood_sum;
    total.matched_points += sums.matched_points;
    total.full_best_likelihood_sum += sums.full_best_likelihood_sum;
    total.full_matched_points += sums.full_matched_points;
  }
  if (with_hessian) total.hessian = total.hessian.selfadjointView<Eigen::Upper>();
  return total;
}

}  // namespace

NdtDerivatives P2dNdt::evaluate(const NdtVoxelMap& map, const Eigen::Isometry3d& pose,
                                const Eigen::Vector3d& center, bool with_hessian) const {
  NdtNeighbourCache cache;
  cache.reset(&map, mode_);
  std::vector<int32_t> list_of_point;
  cache.lookUp(points_, pose, &list_of_point);
  const SumInputs in{&points_,
                     &height_only_,
                     &cache,
                     &list_of_point,
                     NdtScoreConstants::make(params_.outlier_ratio, map.resolution()),
                     pool_.get(),
                     params_.hessian == "gauss_newton"};
  return sumDerivatives(in, pose, center, with_hessian);
}

NdtDerivatives P2dNdt::evaluateAndKeepNeighbours(const NdtVoxelMap& map,
                                                 const Eigen::Isometry3d& pose,
                                                 const Eigen::Vector3d& center, bool with_hessian) {
  if (!cache_.isFor(map, mode_)) cache_.reset(&map, mode_);
  cache_.lookUp(points_, pose, &list_of_point_);
  kept_constants_ = NdtScoreConstants::make(params_.outlier_ratio, map.resolution());
  return evaluateWithKeptNeighbours(pose, center, with_hessian);
}

NdtDerivatives P2dNdt::evaluateWithKeptNeighbours(const Eigen::Isometry3d& pose,
                                                  const Eigen::Vector3d& center,
                                                  bool with_hessian) const {
  const SumInputs in{&points_,
                     &height_only_,
                     &cache_,
                     &list_of_point_,
                     kept_constants_,
                     pool_.get(),
                     params_.hessian == "gauss_newton"};
  return sumDerivatives(in, pose, center, with_hessian);
}

NdtDerivatives P2dNdt::reassociateKeptNeighbours(const Eigen::Isometry3d& pose,
                                                 const Eigen::Vector3d& center,
                                                 const NdtDerivatives& with_kept) {
  previous_list_of_point_.swap(list_of_point_);
  cache_.lookUp(points_, pose, &list_of_point_);
  const SumInputs in{&points_,
                     &height_only_,
                     &cache_,
                     &list_of_point_,
                     kept_constants_,
                     pool_.get(),
                     params_.hessian == "gauss_newton"};
  size_t changed = 0;
  for (size_t i = 0; i < points_.size(); ++i)
    changed += previous_list_of_point_[i] != list_of_point_[i];
  // Each changed point is summed twice (out and in), single-threaded: beyond a third of
  // the points a fresh multi-threaded sum is cheaper.
  if (3 * changed > points_.size()) return sumDerivatives(in, pose, center, true);
  const Eigen::Matrix3d rotation = pose.linear();
  const Eigen::Vector3d translation = pose.translation();
  ChunkSums removed, added;  // in point order: the same sums for any thread count
  for (size_t i = 0; i < points_.size(); ++i) {
    const int32_t before = previous_list_of_point_[i], now = list_of_point_[i];
    if (before == now) continue;
    sumPoint(in, static_cast<int>(i), before, rotation, translation, center, true, &removed);
    sumPoint(in, static_cast<int>(i), now, rotation, translation, center, true, &added);
  }
  NdtDerivatives result = with_kept;
  result.score += added.score - removed.score;
  result.gradient += added.gradient - removed.gradient;
  const Matrix6d change_upper = added.hessian - removed.hessian;
  result.hessian += Matrix6d(change_upper.selfadjointView<Eigen::Upper>());
  result.best_likelihood_sum += added.best_likelihood_sum - removed.best_likelihood_sum;
  result.matched_points += added.matched_points - removed.matched_points;
  result.full_best_likelihood_sum +=
      added.full_best_likelihood_sum - removed.full_best_likelihood_sum;
  result.full_matched_points += added.full_matched_points - removed.full_matched_points;
  return result;
}

}  // namespace ins_ndt_fdie
