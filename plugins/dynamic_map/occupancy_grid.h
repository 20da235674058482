/** @brief A block-hashed 3D log-odds occupancy grid with OctoMap keys: fast per-scan ray casting. */
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

#include <octomap/OcTreeKey.h>  // after <cstdint>: it uses uint16_t without including it

namespace ins_ndt_fdie {

/** Log-odds of one observation and the clamping band (OctoMap's sensor model). */
struct OccupancyModel {
  float hit_log_odds = 0.85f;         ///< an endpoint (OctoMap's prob_hit 0.7)
  float miss_log_odds = -0.4f;        ///< a cell a ray passed through (prob_miss 0.4)
  float clamp_min_log_odds = -2.0f;   ///< (prob 0.12)
  float clamp_max_log_odds = 3.5f;    ///< (prob 0.97)
  /** [1/s] Log-odds a cell loses toward unknown (0) per second without a new observation;
   *  0: no decay. A cell that decays to 0 is unknown again. */
  float decay_log_odds_per_s = 0.0f;
};

/** What one scan's insertion did. */
struct ScanInsertStats {
  size_t endpoints = 0;          ///< distinct endpoint cells (hits)
  size_t free_updates = 0;       ///< distinct cells a ray passed through (misses)
  size_t cells_traversed = 0;    ///< ray steps, duplicates included
  size_t skipped_points = 0;     ///< non-finite or outside the key range
};

/**
 * The cells of an OctoMap at the finest depth (keys identical to OcTree::coordToKey), stored in
 * 8x8x8 blocks in a hash map instead of a pointer tree: a ray visits its cells in a block it
 * already holds, so an update costs a few memory accesses per cell, independent of the map's
 * size. Per scan (insertScan): every endpoint cell gets one hit, every other cell on the rays
 * from the sensor origin one miss (a cell gets at most one update per scan and a hit wins, as
 * OctoMap's insertPointCloud). Rays run from the endpoint toward the origin; with
 * early_termination a ray stops at the first cell an earlier ray of the same scan already
 * cleared: rays converge at the origin, so the rest of the path is the other ray's within a
 * cell (the "ray bundling" of fast OctoMap insertion), and the cost per scan becomes the
 * number of distinct free cells instead of the total ray length.
 */
class OccupancyGrid {
 public:
  struct Cell {
    float log_odds = 0.f;
    float stamp_s = 0.f;  ///< of the last update, from the grid's epoch
    uint32_t mark = 0;    ///< 2 * scan number + 1 if a hit; 0: never observed
  };
  static constexpr int kBlockBits = 3;
  static constexpr int kBlockSide = 1 << kBlockBits;
  static constexpr int kBlockCells = kBlockSide * kBlockSide * kBlockSide;
  struct Block {
    std::array<Cell, kBlockCells> cells;
    uint32_t known = 0;  ///< cells with mark != 0
  };

  OccupancyGrid(double resolution_m, const OccupancyModel& model);

  double resolution() const { return resolution_; }
  const OccupancyModel& model() const { return model_; }
  /** OcTree::coordToKey; nothing outside the key range. */
  std::optional<octomap::OcTreeKey> key(const Eigen::Vector3d& p) const;
  /** OcTree::keyToCoord at the finest depth. */
  Eigen::Vector3d center(const octomap::OcTreeKey& k) const;

  /** Inserts one scan: endpoints in the map frame, rays from `origin` (the sensor) at time t. */
  ScanInsertStats insertScan(const Eigen::Vector3d& origin,
                             const std::vector<Eigen::Vector3f>& endpoints, double t,
                             bool early_termination);

  /** Log-odds of a cell at time t with the decay applied; nothing if unknown. */
  std::optional<float> logOdds(const octomap::OcTreeKey& k, double t) const;
  bool occupied(const octomap::OcTreeKey& k, double t) const {
    const auto l = logOdds(k, t);
    return l && *l > 0.f;
  }
  /** Calls f(key, log_odds) for every known cell at time t (decay applied). */
  template <class F>
  void forEachKnown(double t, F&& f) const;

  /** Drops the blocks whose centre is farther than radius_m from `center` in x-y. */
  size_t forgetBeyond(const Eigen::Vector2d& center_xy, double radius_m);
  /** Makes the cells last observed before scan number `first_kept_scan` unknown. */
  size_t forgetObservedBefore(uint32_t first_kept_scan);
  /** Makes the cells whose log-odds decayed to 0 by time t unknown (reclaims memory). */
  size_t forgetDecayed(double t);

  uint32_t scansInserted() const { return scan_; }
  size_t blockCount() const { return blocks_.size(); }
  size_t knownCells() const;
  size_t memoryBytes() const;

 private:
  Cell* cellAt(int x, int y, int z);  ///< creates the block; keys are in range
  const Cell* findCell(const octomap::OcTreeKey& k) const;
  float effective(const Cell& c, float now_s) const;
  void update(Cell& c, Block& b, float delta, float now_s);
  void removeBlock(uint64_t code);
  static uint64_t blockCode(int x, int y, int z) {
    return (uint64_t(x >> kBlockBits) << 32) | (uint64_t(y >> kBlockBits) << 16) |
           uint64_t(z >> kBlockBits);
  }
  static int cellIndex(int x, int y, int z) {
    const int m = kBlockSide - 1;
    return ((x & m) << (2 * kBlockBits)) | ((y & m) << kBlockBits) | (z & m);
  }

  double resolution_, inverse_resolution_;
  OccupancyModel model_;
  std::unordered_map<uint64_t, std::unique_ptr<Block>> blocks_;
  uint64_t cached_code_ = ~uint64_t(0);
  Block* cached_block_ = nullptr;
  uint32_t scan_ = 0;
  std::optional<double> epoch_s_;
};

template <class F>
void OccupancyGrid::forEachKnown(double t, F&& f) const {
  const float now_s = epoch_s_ ? static_cast<float>(t - *epoch_s_) : 0.f;
  for (const auto& [code, block] : blocks_) {
    if (block->known == 0) continue;
    const int bx = int(code >> 32) << kBlockBits, by = int((code >> 16) & 0xffff) << kBlockBits;
    const int bz = int(code & 0xffff) << kBlockBits;
    for (int i = 0; i < kBlockCells; ++i) {
      const Cell& c = block->cells[i];
      if (c.mark == 0) continue;
      const float l = effective(c, now_s);
      if (l == 0.f) continue;
      const int m = kBlockSide - 1;
      f(octomap::OcTreeKey(bx | (i >> (2 * kBlockBits)), by | ((i >> kBlockBits) & m), bz | (i & m)),
        l);
    }
  }
}

}  // namespace ins_ndt_fdie
