/** @brief Map quality against a ground-truth world: occupied-cell precision/recall, ghost cells. */
#pragma once

#include "occupancy_grid.h"

#include <unordered_map>
#include <vector>

namespace ins_ndt_fdie {

/**
 * A set of cells (OctoMap keys packed in 48 bits), sorted for lookups; 8 bytes per cell. Built
 * from surface points: a point within face_tolerance_m of a cell face lies on the surface the
 * two cells share, so both cells hold it and each is marked with that face (the world's ground
 * at z = 0 and walls at whole metres lie on the faces of 0.2 m cells); face_tolerance_m < 0:
 * each point is in the one cell floor() keys it to.
 */
class CellSet {
 public:
  CellSet() = default;
  /** The cells of `grid`'s resolution holding the points. */
  CellSet(const OccupancyGrid& grid, const std::vector<Eigen::Vector3f>& points,
          double face_tolerance_m = -1.0);
  bool contains(const octomap::OcTreeKey& k) const;
  /** The faces of k that a surface point lies on: bit 2a the face toward -axis a, bit 2a+1 the
   *  face toward +axis a; 0 if none or k is not in the set. */
  uint8_t faces(const octomap::OcTreeKey& k) const;
  size_t size() const { return codes_.size(); }
  static uint64_t code(const octomap::OcTreeKey& k) {
    return (uint64_t(k[0]) << 32) | (uint64_t(k[1]) << 16) | k[2];
  }

 private:
  std::vector<uint64_t> codes_;
  std::vector<uint8_t> faces_;  ///< per code
};

/**
 * Precision: share of the map's occupied cells that are truth cells. Recall: share of the truth
 * cells the map observed (known, free or occupied: rays reached them) that it has occupied;
 * truth the sensor never reached (roofs, occluded backs) is outside what a map can recall.
 */
struct OccupancyScore {
  size_t map_occupied = 0, truth_observed = 0;
  size_t true_positives = 0;  ///< occupied map cells with a truth cell within the tolerance
  size_t recalled = 0;        ///< observed truth cells with an occupied map cell within it
  double precision = 0.0, recall = 0.0;
};
/** @param tolerance_cells 0: the same cell (a truth cell on a face, see CellSet, is also
 *  recalled by an occupied cell across that face: the two cells share the surface); 1: a cell
 *  of the 3x3x3 neighbourhood. */
OccupancyScore scoreAgainstTruth(const OccupancyGrid& map, double t, const CellSet& truth,
                                 int tolerance_cells = 0);

/**
 * Ghost cells of moving objects: cells a moving object's return fell in (and no static truth
 * cell), checked `delay_s` after the object's last return there: still occupied is a ghost.
 */
class GhostTracker {
 public:
  explicit GhostTracker(double delay_s) : delay_s_(delay_s) {}
  /** Cells of moving-object returns at time t. */
  void observe(const std::vector<octomap::OcTreeKey>& cells, double t);
  /** Checks the cells whose object left delay_s ago or more against the map at time t. */
  void check(const OccupancyGrid& map, double t, const CellSet& static_truth);
  size_t checked() const { return checked_; }
  size_t ghosts() const { return ghosts_; }
  double share() const { return checked_ ? double(ghosts_) / checked_ : 0.0; }

 private:
  double delay_s_;
  std::unordered_map<uint64_t, double> last_seen_;  ///< cell code -> time of the last return
  size_t checked_ = 0, ghosts_ = 0;
};

/** Of the cells in `dynamic_cells` that are not static truth, the share occupied in `map`. */
double occupiedShare(const OccupancyGrid& map, double t, const std::vector<uint64_t>& dynamic_cells,
                     const CellSet& static_truth, size_t* considered = nullptr);

}  // namespace ins_ndt_fdie
