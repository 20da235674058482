/** @brief OccupancyGrid: block-hashed log-odds cells, per-scan ray casting, forgetting. */
#include "occupancy_grid.h"

#include "ray_traversal.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

namespace {
constexpr int kKeyOffset = 32768;  // octomap::OcTree's tree_max_val at depth 16
}

OccupancyGrid::OccupancyGrid(double resolution_m, const OccupancyModel& model)
    : resolution_(resolution_m), inverse_resolution_(1.0 / resolution_m), model_(model) {}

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

OccupancyGrid::Cell* OccupancyGrid::cellAt(int x, int y, int z) {
  const uint64_t code = blockCode(x, y, z);
  if (code != cached_code_) {
    auto& slot = blocks_[code];
    if (!slot) slot = std::make_unique<Block>();
    cached_code_ = code;
    cached_block_ = slot.get();
  }
  return &cached_block_->cells[cellIndex(x, y, z)];
}

const OccupancyGrid::Cell* OccupancyGrid::findCell(const octomap::OcTreeKey& k) const {
  const auto it = blocks_.find(blockCode(k[0], k[1], k[2]));
  if (it == blocks_.end()) return nullptr;
  const Cell& c = it->second->cells[cellIndex(k[0], k[1], k[2])];
  return c.mark == 0 ? nullptr : &c;
}

float OccupancyGrid::effective(const Cell& c, float now_s) const {
  if (model_.decay_log_odds_per_s <= 0.f) return c.log_odds;
  const float loss = model_.decay_log_odds_per_s * std::max(0.f, now_s - c.stamp_s);
  return c.log_odds > 0.f ? std::max(0.f, c.log_odds - loss) : std::min(0.f, c.log_odds + loss);
}

void OccupancyGrid::update(Cell& c, Block& b, float delta, float now_s) {
  const float before = c.mark == 0 ? 0.f : effective(c, now_s);
  if (c.mark == 0) ++b.known;
  c.log_odds = std::clamp(before + delta, model_.clamp_min_log_odds, model_.clamp_max_log_odds);
  c.stamp_s = now_s;
}

ScanInsertStats OccupancyGrid::insertScan(const Eigen::Vector3d& origin,
                                          const std::vector<Eigen::Vector3f>& endpoints, double t,
                                          bool early_termination) {
  ScanInsertStats stats;
  if (!epoch_s_) epoch_s_ = t;
  const float now_s = static_cast<float>(t - *epoch_s_);
  const auto origin_key = key(origin);
  if (!origin_key) {
    stats.skipped_points = endpoints.size();
    return stats;
  }
  ++scan_;
  const uint32_t free_mark = 2 * scan_, hit_mark = 2 * scan_ + 1;
  std::vector<octomap::OcTreeKey> hits;
  hits.reserve(endpoints.size());
  for (const Eigen::Vector3f& p : endpoints) {  // 1. the endpoints: one hit per cell
    const auto k = key(p.cast<double>());
    if (!k) {
      ++stats.skipped_points;
      continue;
    }
    Cell* c = cellAt((*k)[0], (*k)[1], (*k)[2]);
    if (c->mark == hit_mark) continue;
    update(*c, *cached_block_, model_.hit_log_odds, now_s);
    c->mark = hit_mark;
    hits.push_back(*k);
  }
  stats.endpoints = hits.size();
  // 2. the rays, from each endpoint cell's centre to the origin: one miss per cell, none on a hit
  const Eigen::Vector3d origin_cells = origin * inverse_resolution_;
  for (const octomap::OcTreeKey& k : hits) {
    const Eigen::Vector3d from(int(k[0]) - kKeyOffset + 0.5, int(k[1]) - kKeyOffset + 0.5,
                               int(k[2]) - kKeyOffset + 0.5);
    traverseCells(from, origin_cells, [&](int x, int y, int z) {
      ++stats.cells_traversed;
      Cell* c = cellAt(x + kKeyOffset, y + kKeyOffset, z + kKeyOffset);
      if (c->mark == hit_mark) return true;
      if (c->mark == free_mark) return !early_termination;
      update(*c, *cached_block_, model_.miss_log_odds, now_s);
      c->mark = free_mark;
      ++stats.free_updates;
      return true;
    });
  }
  return stats;
}

std::optional<float> OccupancyGrid::logOdds(const octomap::OcTreeKey& k, double t) const {
  const Cell* c = findCell(k);
  if (!c) return std::nullopt;
  const float l = effective(*c, epoch_s_ ? static_cast<float>(t - *epoch_s_) : 0.f);
  if (l == 0.f) return std::nullopt;
  return l;
}

void OccupancyGrid::removeBlock(uint64_t code) {
  if (code == cached_code_) cached_code_ = ~uint64_t(0), cached_block_ = nullptr;
  blocks_.erase(code);
}

size_t OccupancyGrid::forgetBeyond(const Eigen::Vector2d& center_xy, double radius_m) {
  std::vector<uint64_t> far;
  const double half_block = 0.5 * kBlockSide;
  for (const auto& [code, block] : blocks_) {
    const double bx = (int(code >> 32) << kBlockBits) - kKeyOffset + half_block;
    const double by = (int((code >> 16) & 0xffff) << kBlockBits) - kKeyOffset + half_block;
    if ((Eigen::Vector2d(bx, by) * resolution_ - center_xy).norm() > radius_m) far.push_back(code);
  }
  for (uint64_t code : far) removeBlock(code);
  return far.size();
}

size_t OccupancyGrid::forgetObservedBefore(uint32_t first_kept_scan) {
  size_t forgotten = 0;
  std::vector<uint64_t> empty;
  for (auto& [code, block] : blocks_) {
    for (Cell& c : block->cells) {
      if (c.mark == 0 || c.mark / 2 >= first_kept_scan) continue;
      c = Cell{};
      --block->known;
      ++forgotten;
    }
    if (block->known == 0) empty.push_back(code);
  }
  for (uint64_t code : empty) removeBlock(code);
  return forgotten;
}

size_t OccupancyGrid::forgetDecayed(double t) {
  if (model_.decay_log_odds_per_s <= 0.f || !epoch_s_) return 0;
  const float now_s = static_cast<float>(t - *epoch_s_);
  size_t forgotten = 0;
  std::vector<uint64_t> empty;
  for (auto& [code, block] : blocks_) {
    for (Cell& c : block->cells) {
      if (c.mark == 0 || effective(c, now_s) != 0.f) continue;
      c = Cell{};
      --block->known;
      ++forgotten;
    }
    if (block->known == 0) empty.push_back(code);
  }
  for (uint64_t code : empty) removeBlock(code);
  return forgotten;
}

size_t OccupancyGrid::knownCells() const {
  size_t n = 0;
  for (const auto& [code, block] : blocks_) n += block->known;
  return n;
}

size_t OccupancyGrid::memoryBytes() const {
  // the blocks, plus the hash map's nodes and buckets
  return blocks_.size() * (sizeof(Block) + sizeof(void*) * 4 + sizeof(uint64_t)) +
         blocks_.bucket_count() * sizeof(void*);
}

}  // namespace ins_ndt_fdie
