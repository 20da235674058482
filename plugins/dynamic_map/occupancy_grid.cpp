/** @brief OccupancyGrid: block-hashed log-odds cells, per-scan ray casting, forgetting. */
#include "occupancy_grid.h"

#include "ray_traversal.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

namespace {
constexpr int kKeyOffset = 32768;  // octomap::OcTree's tree_max_val at depth 16
}

OccupancyGrid::OccupancyGrid(double resolution_m, const OccupancyModel& model, bool with_stamps)
    : resolution_(resolution_m),
      inverse_resolution_(1.0 / resolution_m),
      model_(model),
      with_stamps_(with_stamps || model.decay_log_odds_per_s > 0.f) {
  clearRecentBlocks();
}

std::optional<octomap::OcTreeKey> OccupancyGrid::key(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey k;
  for (int a = 0; a < 3; ++a) {
    const double scaled = std::floor(inverse_resolution_ * p[a]);
    if (!(scaled >= -kKeyOffset && scaled < kKeyOffset)) return std::nullopt;  // NaN too
    k[a] = static_cast<octomap::key_type>(static_cast<int>(scaled) + kKeyOffset);
  }
  return k;
}

Eigen::Vector3d OccupancyGrid::center(const octomap::OcTreeKey& k) const {
  return Eigen::Vector3d((int(k[0]) - kKeyOffset + 0.5) * resolution_,
                         (int(k[1]) - kKeyOffset + 0.5) * resolution_,
                         (int(k[2]) - kKeyOffset + 0.5) * resolution_);
}

OccupancyGrid::Block* OccupancyGrid::lookupBlock(uint64_t code) {
  // Fibonacci hashing: neighbouring blocks (codes differing in any of the three fields) land
  // in different slots
  auto& recent = recent_[(code * 0x9E3779B97F4A7C15ull) >> (64 - kRecentBlockBits)];
  if (recent.first == code) return recent.second;
  auto& slot = blocks_[code];
  if (!slot) {
    slot = std::make_unique<Block>();
    if (with_stamps_) slot->stamps_s = std::make_unique<std::array<float, kBlockCells>>();
  }
  recent = {code, slot.get()};
  return slot.get();
}

inline OccupancyGrid::Block& OccupancyGrid::blockAt(int x, int y, int z) {
  const uint64_t code = blockCode(x, y, z);
  if (code == cached_code_) return *cached_block_;  // the block of the previous cell
  cached_block_ = lookupBlock(code);
  cached_code_ = code;
  Block& b = *cached_block_;
  if (b.scan != scan_) {  // the first visit of this scan: its per-scan marks start empty
    b.marks.fill({});
    b.scan = scan_;
    scan_blocks_.push_back(&b);
  }
  return b;
}

inline void OccupancyGrid::update(Block& b, int i, float delta, float now_s) {
  float before = 0.f;
  if (bit(b.known, i)) {
    before = effective(b, i, now_s);
  } else {
    setBit(b.known, i);
    ++b.known_count;
  }
  b.log_odds[i] = std::clamp(before + delta, model_.clamp_min_log_odds, model_.clamp_max_log_odds);
  if (b.stamps_s) (*b.stamps_s)[i] = now_s;
}

void OccupancyGrid::applyMarks(Block& b, float now_s) {
  for (size_t w = 0; w < b.marks.size(); ++w) {
    const int base = int(w) * 64;
    for (uint64_t bits = b.marks[w].hit; bits != 0; bits &= bits - 1)
      update(b, base + __builtin_ctzll(bits), model_.hit_log_odds, now_s);
    for (uint64_t bits = b.marks[w].on_ray & ~b.marks[w].hit; bits != 0; bits &= bits - 1)
      update(b, base + __builtin_ctzll(bits), model_.miss_log_odds, now_s);
  }
}

ScanInsertStats OccupancyGrid::insertScan(const Eigen::Vector3d& origin,
                                          const std::vector<Eigen::Vector3f>& endpoints, double t,
                                          int stop_after_cleared_cells) {
  ScanInsertStats stats;
  const auto origin_key = key(origin);
  if (!origin_key || !std::isfinite(t)) {
    stats.skipped_points = endpoints.size();
    return stats;
  }
  if (!epoch_s_) epoch_s_ = t;
  const float now_s = static_cast<float>(t - *epoch_s_);
  ++scan_;
  cached_code_ = ~uint64_t(0);  // its marks are of the previous scan
  scan_blocks_.clear();
  hits_.clear();
  for (const Eigen::Vector3f& p : endpoints) {  // 1. the endpoint cells, each marked once
    const auto k = key(p.cast<double>());
    if (!k) {
      ++stats.skipped_points;
      continue;
    }
    Block& b = blockAt((*k)[0], (*k)[1], (*k)[2]);
    const int i = cellIndex((*k)[0], (*k)[1], (*k)[2]);
    uint64_t& hit = b.marks[i >> 6].hit;
    if (hit & mask(i)) continue;
    hit |= mask(i);
    hits_.push_back(*k);
  }
  stats.endpoints = hits_.size();
  // 2. the rays, from each endpoint cell's centre to the origin: a cell is marked free once,
  // never on a hit
  const Eigen::Vector3d origin_cells = origin * inverse_resolution_;
  for (const octomap::OcTreeKey& k : hits_) {
    const Eigen::Vector3d from(int(k[0]) - kKeyOffset + 0.5, int(k[1]) - kKeyOffset + 0.5,
                               int(k[2]) - kKeyOffset + 0.5);
    int cleared_in_a_row = 0;
    const bool grazing =
        model_.protect_grazed_layer_min_drop_m >= 0.f &&
        (int((*origin_key)[2]) - int(k[2])) * resolution_ >= model_.protect_grazed_layer_min_drop_m;
    const int grazed_layer = grazing ? k[2] : -1;
    bool in_grazed_layer = grazed_layer >= 0;
    traverseCells(from, origin_cells, [&](int x, int y, int z) {
      ++stats.cells_traversed;
      x += kKeyOffset, y += kKeyOffset, z += kKeyOffset;
      if (in_grazed_layer) {
        if (z == grazed_layer) return true;  // still along the grazed surface: not cleared
        in_grazed_layer = false;
      }
      Block& b = blockAt(x, y, z);
      const int i = cellIndex(x, y, z);
      ScanMarks& marks = b.marks[i >> 6];
      if (marks.hit & mask(i)) return true;
      if (marks.on_ray & mask(i))
        return stop_after_cleared_cells <= 0 || ++cleared_in_a_row < stop_after_cleared_cells;
      cleared_in_a_row = 0;
      marks.on_ray |= mask(i);
      ++stats.free_updates;
      return true;
    });
  }
  // 3. one bulk update, block by block: the cells' log-odds and stamps are touched once, in
  // memory order, instead of at random along the rays
  for (Block* b : scan_blocks_) applyMarks(*b, now_s);
  return stats;
}

std::optional<float> OccupancyGrid::logOdds(const octomap::OcTreeKey& k, double t) const {
  const auto it = blocks_.find(blockCode(k[0], k[1], k[2]));
  if (it == blocks_.end()) return std::nullopt;
  const int i = cellIndex(k[0], k[1], k[2]);
  if (!bit(it->second->known, i)) return std::nullopt;
  const float l = effective(*it->second, i, epoch_s_ ? static_cast<float>(t - *epoch_s_) : 0.f);
  if (l == 0.f) return std::nullopt;
  return l;
}

void OccupancyGrid::removeBlocks(const std::vector<uint64_t>& codes) {
  for (uint64_t code : codes) blocks_.erase(code);
  if (!codes.empty()) clearRecentBlocks();
}

void OccupancyGrid::forget(Block& b, int i) {
  clearBit(b.known, i);
  b.log_odds[i] = 0.f;
  --b.known_count;
}

template <class Drop>
size_t OccupancyGrid::forgetCells(Drop&& drop) {
  size_t forgotten = 0;
  std::vector<uint64_t> empty;
  for (auto& [code, block] : blocks_) {
    for (int i = 0; i < kBlockCells; ++i) {
      if (!bit(block->known, i) || !drop(*block, i)) continue;
      forget(*block, i);
      ++forgotten;
    }
    if (block->known_count == 0) empty.push_back(code);
  }
  removeBlocks(empty);
  return forgotten;
}

size_t OccupancyGrid::forgetBeyond(const Eigen::Vector2d& center_xy, double radius_m) {
  std::vector<uint64_t> far;
  const double half_block = 0.5 * kBlockSide;
  for (const auto& [code, block] : blocks_) {
    const double bx = (int(code >> 32) << kBlockBits) - kKeyOffset + half_block;
    const double by = (int((code >> 16) & 0xffff) << kBlockBits) - kKeyOffset + half_block;
    if ((Eigen::Vector2d(bx, by) * resolution_ - center_xy).norm() > radius_m) far.push_back(code);
  }
  removeBlocks(far);
  return far.size();
}

size_t OccupancyGrid::forgetNotObservedSince(double t) {
  if (!with_stamps_ || !epoch_s_) return 0;
  const float since_s = static_cast<float>(t - *epoch_s_);
  return forgetCells([&](const Block& b, int i) { return (*b.stamps_s)[i] < since_s; });
}

size_t OccupancyGrid::forgetDecayed(double t) {
  if (model_.decay_log_odds_per_s <= 0.f || !epoch_s_) return 0;
  const float now_s = static_cast<float>(t - *epoch_s_);
  return forgetCells([&](const Block& b, int i) { return effective(b, i, now_s) == 0.f; });
}

size_t OccupancyGrid::knownCells() const {
  size_t n = 0;
  for (const auto& [code, block] : blocks_) n += block->known_count;
  return n;
}

size_t OccupancyGrid::memoryBytes() const {
  // the blocks (and their stamps), plus the hash map's nodes and buckets
  const size_t block_bytes = sizeof(Block) + (with_stamps_ ? kBlockCells * sizeof(float) : 0);
  return blocks_.size() * (block_bytes + 4 * sizeof(void*) + sizeof(uint64_t)) +
         blocks_.bucket_count() * sizeof(void*);
}

}  // namespace ins_ndt_fdie
