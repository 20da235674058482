/** @brief Map quality: cell sets, precision/recall against truth, ghost cells of moving objects. */
#include "map_quality.h"

#include <algorithm>

namespace ins_ndt_fdie {

namespace {
octomap::OcTreeKey keyOf(uint64_t code) {
  return octomap::OcTreeKey((code >> 32) & 0xffff, (code >> 16) & 0xffff, code & 0xffff);
}
}  // namespace

CellSet::CellSet(const OccupancyGrid& grid, const std::vector<Eigen::Vector3f>& points) {
  codes_.reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    if (const auto k = grid.key(p.cast<double>())) codes_.push_back(code(*k));
  std::sort(codes_.begin(), codes_.end());
  codes_.erase(std::unique(codes_.begin(), codes_.end()), codes_.end());
}

bool CellSet::contains(const octomap::OcTreeKey& k) const {
  return std::binary_search(codes_.begin(), codes_.end(), code(k));
}

namespace {
/** Whether pred(key) holds for a key within `tolerance` cells of k (Chebyshev distance). */
template <class Pred>
bool anyNear(const octomap::OcTreeKey& k, int tolerance, Pred&& pred) {
  for (int dx = -tolerance; dx <= tolerance; ++dx)
    for (int dy = -tolerance; dy <= tolerance; ++dy)
      for (int dz = -tolerance; dz <= tolerance; ++dz)
        if (pred(octomap::OcTreeKey(k[0] + dx, k[1] + dy, k[2] + dz))) return true;
  return false;
}
}  // namespace

OccupancyScore scoreAgainstTruth(const OccupancyGrid& map, double t, const CellSet& truth,
                                 int tolerance_cells) {
  OccupancyScore s;
  const auto is_truth = [&](const octomap::OcTreeKey& k) { return truth.contains(k); };
  const auto is_occupied = [&](const octomap::OcTreeKey& k) { return map.occupied(k, t); };
  map.forEachKnown(t, [&](const octomap::OcTreeKey& k, float log_odds) {
    if (log_odds > 0.f) {
      ++s.map_occupied;
      s.true_positives += anyNear(k, tolerance_cells, is_truth);
    }
    if (truth.contains(k)) {
      ++s.truth_observed;
      s.recalled += log_odds > 0.f || anyNear(k, tolerance_cells, is_occupied);
    }
  });
  s.precision = s.map_occupied ? double(s.true_positives) / s.map_occupied : 0.0;
  s.recall = s.truth_observed ? double(s.recalled) / s.truth_observed : 0.0;
  return s;
}

void GhostTracker::observe(const std::vector<octomap::OcTreeKey>& cells, double t) {
  for (const octomap::OcTreeKey& k : cells) last_seen_[CellSet::code(k)] = t;
}

void GhostTracker::check(const OccupancyGrid& map, double t, const CellSet& static_truth) {
  for (auto it = last_seen_.begin(); it != last_seen_.end();) {
    if (t - it->second < delay_s_) {
      ++it;
      continue;
    }
    const octomap::OcTreeKey k = keyOf(it->first);
    if (!static_truth.contains(k)) {
      ++checked_;
      ghosts_ += map.occupied(k, t);
    }
    it = last_seen_.erase(it);
  }
}

double occupiedShare(const OccupancyGrid& map, double t, const std::vector<uint64_t>& dynamic_cells,
                     const CellSet& static_truth, size_t* considered) {
  size_t n = 0, occupied = 0;
  for (uint64_t code : dynamic_cells) {
    const octomap::OcTreeKey k = keyOf(code);
    if (static_truth.contains(k)) continue;
    ++n;
    occupied += map.occupied(k, t);
  }
  if (considered) *considered = n;
  return n ? double(occupied) / n : 0.0;
}

}  // namespace ins_ndt_fdie
