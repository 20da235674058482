/** @brief A block-hashed 3D log-odds occupancy grid with OctoMap keys: fast per-scan ray casting.
 */
#pragma once

#include <Eigen/Core>

#include <algorithm>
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
  float hit_log_odds = 0.85f;        ///< an endpoint (OctoMap's prob_hit 0.7)
  float miss_log_odds = -0.4f;       ///< a cell a ray passed through (prob_miss 0.4)
  float clamp_min_log_odds = -2.0f;  ///< (prob 0.12)
  float clamp_max_log_odds = 3.5f;   ///< (prob 0.97)
  /** [1/s] Log-odds a cell loses toward unknown (0) per second without a new observation;
   *  0: no decay. A cell that decays to 0 is unknown again. */
  float decay_log_odds_per_s = 0.0f;
  /** [m] A ray to an endpoint at least this far below the sensor (the ground and what stands
   *  on it) does not clear the cells of the endpoint's height layer next to the endpoint: a
   *  ray grazing the ground would otherwise clear the ground cells it skims for metres. < 0:
   *  off. Higher endpoints (walls) keep their whole rays, which clear what moved before them. */
  float protect_grazed_layer_min_drop_m = 1.2f;
};

/** What one scan's insertion did. */
struct ScanInsertStats {
  size_t endpoints = 0;        ///< distinct endpoint cells (hits)
  size_t free_updates = 0;     ///< distinct cells a ray passed through (misses)
  size_t cells_traversed = 0;  ///< ray steps, duplicates included
  size_t skipped_points = 0;   ///< non-finite or outside the key range
};

/**
 * The cells of an OctoMap at the finest depth (keys identical to OcTree::coordToKey), stored in
 * 8x8x8 blocks in a hash map instead of a pointer tree: a ray visits its cells in a block it
 * already holds, so an update costs a few memory accesses per cell, independent of the map's
 * size. Per scan (insertScan): every endpoint cell gets one hit, every other cell on the rays
 * from the sensor origin one miss (a cell gets at most one update per scan and a hit wins, as
 * OctoMap's insertPointCloud). The rays only mark cells (bits of the blocks they visit); the
 * log-odds are updated afterwards in one pass over the marked blocks. Rays run from the endpoint
 * toward the origin, so they converge: optionally a ray stops once it has run through a number of
 * cells in a row that earlier rays of the scan cleared (it has joined their bundle; the rest of its
 * path is theirs), which bounds the cost near the sensor where all rays meet. A cell costs 4 bytes
 * (8 with stamps) and 3 bits.
 */
class OccupancyGrid {
 public:
  static constexpr int kBlockBits = 3;
  static constexpr int kBlockSide = 1 << kBlockBits;
  static constexpr int kBlockCells = kBlockSide * kBlockSide * kBlockSide;
  using CellBits = std::array<uint64_t, kBlockCells / 64>;
  /** 8x8x8 cells: log-odds (4 bytes a cell; + 4 for the stamp when decay is on) and bit sets. */
  /** One scan's marks of 64 cells: on a ray (a miss), an endpoint (a hit); side by side, as a
   *  ray tests both. */
  struct ScanMarks {
    uint64_t on_ray = 0, hit = 0;
  };
  struct Block {
    // first what a ray reads (one or two cache lines), then the cells
    uint32_t scan = 0;  ///< the scan the marks are of
    uint32_t known_count = 0;
    std::array<ScanMarks, kBlockCells / 64> marks{};
    CellBits known{};  ///< observed at least once
    std::array<float, kBlockCells> log_odds{};
    std::unique_ptr<std::array<float, kBlockCells>> stamps_s;  ///< of the last update (decay)
  };

  /** @param with_stamps keep each cell's last update time (needed for decay and
   *  forgetNotObservedSince; 4 more bytes a cell). Decay in `model` implies it. */
  OccupancyGrid(double resolution_m, const OccupancyModel& model, bool with_stamps = false);

  double resolution() const { return resolution_; }
  const OccupancyModel& model() const { return model_; }
  /** OcTree::coordToKey; nothing outside the key range. */
  std::optional<octomap::OcTreeKey> key(const Eigen::Vector3d& p) const;
  /** OcTree::keyToCoord at the finest depth. */
  Eigen::Vector3d center(const octomap::OcTreeKey& k) const;

  /** Inserts one scan: endpoints in the map frame, rays from `origin` (the sensor) at time t;
   *  a ray stops after stop_after_cleared_cells cells in a row that this scan already cleared
   *  (0: rays run to the origin; every cell on them is updated once). */
  ScanInsertStats insertScan(const Eigen::Vector3d& origin,
                             const std::vector<Eigen::Vector3f>& endpoints, double t,
                             int stop_after_cleared_cells = 0);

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
  /** Makes the cells not updated since time t unknown (needs stamps; else 0). */
  size_t forgetNotObservedSince(double t);
  /** Makes the cells whose log-odds decayed to 0 by time t unknown (reclaims memory). */
  size_t forgetDecayed(double t);

  uint32_t scansInserted() const { return scan_; }
  size_t blockCount() const { return blocks_.size(); }
  size_t knownCells() const;
  size_t memoryBytes() const;

 private:
  /** The block of a cell (created if missing) and the cell's index; keys are in range. */
  Block& blockAt(int x, int y, int z);
  Block* lookupBlock(uint64_t code);
  void clearRecentBlocks() {
    std::fill(recent_.begin(), recent_.end(), std::make_pair(~uint64_t(0), nullptr));
    cached_code_ = ~uint64_t(0), cached_block_ = nullptr;
  }
  float effective(const Block& b, int i, float now_s) const {
    const float l = b.log_odds[i];
    if (model_.decay_log_odds_per_s <= 0.f) return l;
    const float loss = model_.decay_log_odds_per_s * std::max(0.f, now_s - (*b.stamps_s)[i]);
    return l > 0.f ? std::max(0.f, l - loss) : std::min(0.f, l + loss);
  }
  void update(Block& b, int i, float delta, float now_s);
  /** The scan's updates of a block: a hit per hit mark, a miss per other mark. */
  void applyMarks(Block& b, float now_s);
  void forget(Block& b, int i);
  template <class Drop>
  size_t forgetCells(Drop&& drop);
  void removeBlocks(const std::vector<uint64_t>& codes);
  static bool bit(const CellBits& bits, int i) { return (bits[i >> 6] >> (i & 63)) & 1u; }
  static void setBit(CellBits& bits, int i) { bits[i >> 6] |= uint64_t(1) << (i & 63); }
  static void clearBit(CellBits& bits, int i) { bits[i >> 6] &= ~(uint64_t(1) << (i & 63)); }
  static uint64_t mask(int i) { return uint64_t(1) << (i & 63); }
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
  bool with_stamps_;
  std::unordered_map<uint64_t, std::unique_ptr<Block>> blocks_;
  uint64_t cached_code_ = ~uint64_t(0);
  Block* cached_block_ = nullptr;
  /** Recently used blocks by code (direct mapped): neighbouring rays share blocks, so most
   *  block changes of a ray are found here instead of in the hash map. */
  static constexpr int kRecentBlockBits = 14;  ///< 16384 slots (256 kB, about a scan's blocks)
  static constexpr size_t kRecentBlocks = size_t(1) << kRecentBlockBits;
  std::vector<std::pair<uint64_t, Block*>> recent_ =
      std::vector<std::pair<uint64_t, Block*>>(kRecentBlocks);
  uint32_t scan_ = 0;
  std::optional<double> epoch_s_;
  std::vector<Block*> scan_blocks_;       ///< visited by the scan being inserted
  std::vector<octomap::OcTreeKey> hits_;  ///< its endpoint cells
};

template <class F>
void OccupancyGrid::forEachKnown(double t, F&& f) const {
  const float now_s = epoch_s_ ? static_cast<float>(t - *epoch_s_) : 0.f;
  const int m = kBlockSide - 1;
  for (const auto& [code, block] : blocks_) {
    if (block->known_count == 0) continue;
    const int bx = int(code >> 32) << kBlockBits, by = int((code >> 16) & 0xffff) << kBlockBits;
    const int bz = int(code & 0xffff) << kBlockBits;
    for (int i = 0; i < kBlockCells; ++i) {
      if (!bit(block->known, i)) continue;
      const float l = effective(*block, i, now_s);
      if (l == 0.f) continue;
      f(octomap::OcTreeKey(bx | (i >> (2 * kBlockBits)), by | ((i >> kBlockBits) & m),
                           bz | (i & m)),
        l);
    }
  }
}

}  // namespace ins_ndt_fdie
