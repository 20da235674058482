/** @brief Map quality: cell sets, precision/recall against truth, ghost cells of moving objects. */
#include "map_quality.h"

#include <algorithm>

namespace ins_ndt_fdie {

namespace {
octomap::OcTreeKey keyOf(uint64_t code) {
  return octomap::OcTreeKey((code >> 32) & 0xffff, (code >> 16) & 0xffff, code & 0xffff);
}
}  // namespace

CellSet::CellSet(const OccupancyGrid& grid, const std::vector<Eigen::Vector3f>& points,
                 double face_tolerance_m) {
  std::vector<std::pair<uint64_t, uint8_t>> cells;  // code, faces
  cells.reserve(points.size());
  const double r = grid.resolution(), tolerance = face_tolerance_m / r;
  for (const Eigen::Vector3f& point : points) {
    const Eigen::Vector3d p = point.cast<double>();
    const auto k = grid.key(p);
    if (!k) continue;
    const Eigen::Vector3d corner = grid.center(*k) - Eigen::Vector3d::Constant(0.5 * r);
    int low[3], high[3];  // the cell range along each axis that the point touches
    for (int a = 0; a < 3; ++a) {
      const double f = (p[a] - corner[a]) / r;  // in [0, 1) within the cell
      low[a] = f < tolerance ? -1 : 0;
      high[a] = f > 1.0 - tolerance ? 1 : 0;
    }
    for (int dx = low[0]; dx <= high[0]; ++dx)
      for (int dy = low[1]; dy <= high[1]; ++dy)
        for (int dz = low[2]; dz <= high[2]; ++dz) {
          const int d[3] = {dx, dy, dz};
          uint8_t faces = 0;
          for (int a = 0; a < 3; ++a) {
            if (low[a] == 0 && high[a] == 0) continue;  // not on a face of this axis
            const bool upper_cell = d[a] == high[a] && high[a] > low[a];
            // the shared face is on the cell's - side for the upper cell, + side for the lower
            faces |= uint8_t(1u << (2 * a + (upper_cell ? 0 : 1)));
          }
          cells.emplace_back(code(octomap::OcTreeKey(k->k[0] + dx, k->k[1] + dy, k->k[2] + dz)),
                             faces);
        }
  }
  std::sort(cells.begin(), cells.end());
  for (const auto& [c, f] : cells) {
    if (!codes_.empty() && codes_.back() == c) {
      faces_.back() |= f;
      continue;
    }
    codes_.push_back(c);
    faces_.push_back(f);
  }
}

bool CellSet::contains(const octomap::OcTreeKey& k) const {
  return std::binary_search(codes_.begin(), codes_.end(), code(k));
}

uint8_t CellSet::faces(const octomap::OcTreeKey& k) const {
  const auto it = std::lower_bound(codes_.begin(), codes_.end(), code(k));
  return it != codes_.end() && *it == code(k) ? faces_[it - codes_.begin()] : 0;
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

/** Whether pred holds for the cell across one of k's faces (CellSet::faces bits). */
template <class Pred>
bool acrossFace(const octomap::OcTreeKey& k, uint8_t faces, Pred&& pred) {
  for (int bit = 0; bit < 6; ++bit) {
    if (!(faces >> bit & 1u)) continue;
    octomap::OcTreeKey n = k;
    n[bit / 2] += bit % 2 ? 1 : -1;
    if (pred(n)) return true;
  }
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
      s.recalled += log_odds > 0.f || anyNear(k, tolerance_cells, is_occupied) ||
                    acrossFace(k, truth.faces(k), is_occupied);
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
