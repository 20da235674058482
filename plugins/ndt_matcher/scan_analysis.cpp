/** @brief Ground removal, cell-based Euclidean clustering and the pure/IDM-NDT decision. */
#include "scan_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace ins_ndt_fdie {
namespace {

constexpr double kGroundLevelQuantile = 0.1;  // mostly ground for a roof-mounted LiDAR

bool cellKey(const Eigen::Vector3f& p, double inverse_cell, bool planar, uint64_t* key) {
  int64_t c[3];
  if (!voxelCoordOf(p.cast<double>(), inverse_cell, c)) return false;
  return packVoxelKey(c[0], c[1], planar ? 0 : c[2], key);
}

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];  // path halving
    return i;
  }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

/** Points of the clustering input grouped by cell (counting sort) with each cell's box. */
struct CellGrid {
  VoxelHashIndex index;
  std::vector<uint64_t> keys;
  std::vector<int> begin;          // cell c holds sorted_points[begin[c], begin[c + 1])
  std::vector<int> sorted_points;  // entries of `indices`
  std::vector<Eigen::Vector3f> box_min, box_max;
};

CellGrid buildCellGrid(const PointCloudXYZ& points, const std::vector<int>& indices, double cell_m,
                       std::vector<int>* cell_of_entry) {
  CellGrid grid;
  grid.index.reserve(indices.size() / 4 + 16);
  cell_of_entry->assign(indices.size(), -1);
  std::vector<int> counts;
  for (size_t e = 0; e < indices.size(); ++e) {
    uint64_t key = 0;
    if (!cellKey(points[indices[e]], 1.0 / cell_m, false, &key)) continue;
    bool inserted = false;
    const int cell = grid.index.findOrInsert(key, static_cast<int>(grid.keys.size()), &inserted);
    if (inserted) grid.keys.push_back(key), counts.push_back(0);
    ++counts[cell];
    (*cell_of_entry)[e] = cell;
  }
  const size_t cells = grid.keys.size();
  grid.begin.assign(cells + 1, 0);
  for (size_t c = 0; c < cells; ++c) grid.begin[c + 1] = grid.begin[c] + counts[c];
  std::vector<int> fill(grid.begin.begin(), grid.begin.end() - 1);
  grid.sorted_points.assign(grid.begin.back(), -1);
  grid.box_min.assign(cells, Eigen::Vector3f::Constant(1e30f));
  grid.box_max.assign(cells, Eigen::Vector3f::Constant(-1e30f));
  for (size_t e = 0; e < indices.size(); ++e) {
    const int cell = (*cell_of_entry)[e];
    if (cell < 0) continue;
    grid.sorted_points[fill[cell]++] = static_cast<int>(e);
    grid.box_min[cell] = grid.box_min[cell].cwiseMin(points[indices[e]]);
    grid.box_max[cell] = grid.box_max[cell].cwiseMax(points[indices[e]]);
  }
  return grid;
}

bool cellsTouch(const CellGrid& grid, const PointCloudXYZ& points, const std::vector<int>& indices,
                int a, int b, float tolerance2) {
  const Eigen::Vector3f gap = (grid.box_min[b] - grid.box_max[a])
                                  .cwiseMax(grid.box_min[a] - grid.box_max[b])
                                  .cwiseMax(0.0f);
  if (gap.squaredNorm() > tolerance2) return false;
  const Eigen::Vector3f span = (grid.box_max[b] - grid.box_min[a])
                                   .cwiseAbs()
                                   .cwiseMax((grid.box_max[a] - grid.box_min[b]).cwiseAbs());
  if (span.squaredNorm() <= tolerance2) return true;  // every pair is within tolerance
  for (int i = grid.begin[a]; i < grid.begin[a + 1]; ++i) {
    const Eigen::Vector3f& p = points[indices[grid.sorted_points[i]]];
    const Eigen::Vector3f to_box =
        (grid.box_min[b] - p).cwiseMax(p - grid.box_max[b]).cwiseMax(0.0f);
    if (to_box.squaredNorm() > tolerance2) continue;  // p is too far from every point of b
    for (int j = grid.begin[b]; j < grid.begin[b + 1]; ++j) {
      if ((points[indices[grid.sorted_points[j]]] - p).squaredNorm() <= tolerance2) return true;
    }
  }
  return false;
}

std::string describe(const ScanAnalysis& a, const ScanAnalysisParams& p) {
  char text[256];
  const bool by_count = a.cluster_count >= p.pure_ndt_min_clusters;
  const bool by_share = a.along_track_share >= p.pure_ndt_min_along_track_share;
  std::snprintf(text, sizeof(text), "%s: %d clusters %s %d, along-track share %.2f %s %.2f",
                a.use_idm ? "IDM-NDT" : "pure NDT", a.cluster_count, by_count ? ">=" : "<",
                p.pure_ndt_min_clusters, a.along_track_share, by_share ? ">=" : "<",
                p.pure_ndt_min_along_track_share);
  return text;
}

}  // namespace

std::vector<uint8_t> groundMask(const PointCloudXYZ& points, const ScanAnalysisParams& params) {
  std::vector<uint8_t> ground(points.size(), 0);
  std::vector<float> heights;
  heights.reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    if (p.allFinite()) heights.push_back(p.z());
  if (heights.empty()) return ground;
  const size_t nth = static_cast<size_t>(kGroundLevelQuantile * (heights.size() - 1));
  std::nth_element(heights.begin(), heights.begin() + nth, heights.end());
  const float max_ground_cell_min = heights[nth] + static_cast<float>(params.ground_max_step_m);

  VoxelHashIndex cells;
  cells.reserve(points.size() / 8 + 16);
  std::vector<float> cell_min;
  std::vector<int> cell_of(points.size(), -1);
  for (size_t i = 0; i < points.size(); ++i) {
    uint64_t key = 0;
    if (!points[i].allFinite() || !cellKey(points[i], 1.0 / params.ground_cell_m, true, &key)) {
      continue;
    }
    bool inserted = false;
    const int cell = cells.findOrInsert(key, static_cast<int>(cell_min.size()), &inserted);
    if (inserted) cell_min.push_back(points[i].z());
    cell_min[cell] = std::min(cell_min[cell], points[i].z());
    cell_of[i] = cell;
  }
  // A cell's ground reference is the lowest point of its 3 x 3 cell neighbourhood: an object
  // standing in a cell where no ground was seen (far rings are sparse) keeps its foot.
  std::vector<float> reference(cell_min.size());
  std::vector<uint64_t> keys(cell_min.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (cell_of[i] >= 0) cellKey(points[i], 1.0 / params.ground_cell_m, true, &keys[cell_of[i]]);
  }
  for (size_t cell = 0; cell < cell_min.size(); ++cell) {
    const VoxelCoord c = unpackVoxelKey(keys[cell]);
    reference[cell] = cell_min[cell];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        uint64_t key = 0;
        if (!packVoxelKey(int64_t{c.x} + dx, int64_t{c.y} + dy, 0, &key)) continue;
        const int other = cells.find(key);
        if (other >= 0) reference[cell] = std::min(reference[cell], cell_min[other]);
      }
  }
  const float tolerance = static_cast<float>(params.ground_tolerance_m);
  for (size_t i = 0; i < points.size(); ++i) {
    const int cell = cell_of[i];
    if (cell < 0 || reference[cell] > max_ground_cell_min) continue;
    ground[i] = points[i].z() <= reference[cell] + tolerance;
  }
  return ground;
}

std::vector<int> euclideanClusterLabels(const PointCloudXYZ& points,
                                        const std::vector<int>& indices, double tolerance_m) {
  std::vector<int> cell_of_entry;
  const CellGrid grid =
      buildCellGrid(points, indices, tolerance_m / std::sqrt(3.0) * 0.999, &cell_of_entry);
  const int cells = static_cast<int>(grid.keys.size());
  UnionFind sets(cells);
  const float tolerance2 = static_cast<float>(tolerance_m * tolerance_m);
  // Cells are tolerance/sqrt(3) wide: points three cells apart are farther than tolerance.
  // Each pair of cells once: the cells within +-2 of a cell that come after it in x-y-z order.
  // They are found by column (x, y): cells sorted by key are grouped by column and sorted by z
  // within it, so one probe per neighbour column (13) replaces one per offset (62).
  std::vector<int> sorted(cells);
  std::iota(sorted.begin(), sorted.end(), 0);
  std::sort(sorted.begin(), sorted.end(),
            [&](int a, int b) { return grid.keys[a] < grid.keys[b]; });
  constexpr uint64_t kZMask = (uint64_t{1} << 21) - 1;
  VoxelHashIndex columns;  // column key (z bits cleared) -> first position in `sorted`
  columns.reserve(cells / 2 + 16);
  std::vector<int> column_end;  // by column number: one past its last position
  std::vector<int> column_of_position(cells);
  for (int i = 0; i < cells; ++i) {
    bool inserted = false;
    const int column = columns.findOrInsert(grid.keys[sorted[i]] & ~kZMask,
                                            static_cast<int>(column_end.size()), &inserted);
    if (inserted) column_end.push_back(i);
    column_end[column] = i + 1;
    column_of_position[i] = column;
  }
  std::vector<int> column_begin(column_end.size());
  for (int i = cells - 1; i >= 0; --i) column_begin[column_of_position[i]] = i;
  for (int a = 0; a < cells; ++a) {
    const VoxelCoord c = unpackVoxelKey(grid.keys[a]);
    for (int dx = 0; dx <= 2; ++dx)
      for (int dy = -2; dy <= 2; ++dy) {
        if (dx == 0 && dy < 0) continue;  // those columns come before this one
        uint64_t key = 0;
        if (!packVoxelKey(int64_t{c.x} + dx, int64_t{c.y} + dy, 0, &key)) continue;
        const int column = columns.find(key & ~kZMask);
        if (column < 0) continue;
        const int z_min = dx == 0 && dy == 0 ? c.z + 1 : c.z - 2;  // own column: above only
        for (int i = column_begin[column]; i < column_end[column]; ++i) {
          const int b = sorted[i];
          const int z = unpackVoxelKey(grid.keys[b]).z;
          if (z < z_min) continue;
          if (z > c.z + 2) break;  // sorted by z
          if (sets.find(a) == sets.find(b)) continue;
          if (cellsTouch(grid, points, indices, a, b, tolerance2)) sets.join(a, b);
        }
      }
  }
  std::vector<int> labels(indices.size(), -1), label_of_root(cells, -1);
  int next_label = 0;
  for (size_t e = 0; e < indices.size(); ++e) {
    if (cell_of_entry[e] < 0) continue;
    const int root = sets.find(cell_of_entry[e]);
    if (label_of_root[root] < 0) label_of_root[root] = next_label++;
    labels[e] = label_of_root[root];
  }
  return labels;
}

ScanAnalysis analyzeScan(const PointCloudXYZ& points_vehicle, const ScanAnalysisParams& params) {
  ScanAnalysis analysis;
  analysis.ground = groundMask(points_vehicle, params);
  const std::vector<uint8_t>& ground = analysis.ground;
  std::vector<int> non_ground;
  non_ground.reserve(points_vehicle.size());
  for (size_t i = 0; i < points_vehicle.size(); ++i) {
    if (ground[i]) {
      ++analysis.ground_points;
    } else if (points_vehicle[i].allFinite()) {
      non_ground.push_back(static_cast<int>(i));
    }
  }
  analysis.non_ground_points = static_cast<int>(non_ground.size());
  const std::vector<int> labels =
      euclideanClusterLabels(points_vehicle, non_ground, params.cluster_tolerance_m);
  const int label_count = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
  std::vector<int> sizes(label_count, 0);
  for (int label : labels)
    if (label >= 0) ++sizes[label];
  int along_track = 0;
  for (size_t e = 0; e < non_ground.size(); ++e) {
    if (labels[e] < 0 || sizes[labels[e]] < params.cluster_min_points) continue;
    ++analysis.clustered_points;
    const Eigen::Vector3f& p = points_vehicle[non_ground[e]];
    along_track += std::abs(p.x()) > std::abs(p.y());  // forward or backward quadrant
  }
  for (int size : sizes)
    if (size >= params.cluster_min_points) analysis.cluster_sizes.push_back(size);
  std::sort(analysis.cluster_sizes.rbegin(), analysis.cluster_sizes.rend());
  analysis.cluster_count = static_cast<int>(analysis.cluster_sizes.size());
  analysis.along_track_share =
      analysis.clustered_points > 0 ? double(along_track) / analysis.clustered_points : 0.0;
  analysis.use_idm = !(analysis.cluster_count >= params.pure_ndt_min_clusters ||
                       analysis.along_track_share >= params.pure_ndt_min_along_track_share);
  analysis.reason = describe(analysis, params);
  return analysis;
}

}  // namespace ins_ndt_fdie
