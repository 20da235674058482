/** @brief Integer voxel keys and an open-addressing hash index (key -> dense index), no PCL. */
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace ins_ndt_fdie {

/** A point cloud in any frame; float is plenty for sensor-frame coordinates (< 300 m). */
using PointCloudXYZ = std::vector<Eigen::Vector3f>;

/** Integer coordinates of a voxel (a 2D grid cell uses z = 0). */
struct VoxelCoord {
  int32_t x = 0, y = 0, z = 0;
};

/** 21 bits per axis: |coordinate| < 2^20, i.e. +-1048 km at 1 m voxels, +-105 km at 0.1 m. */
constexpr int32_t kVoxelCoordLimit = 1 << 20;

/** Packs in-range coordinates into a 63-bit key; false if any axis is out of range. */
inline bool packVoxelKey(int64_t x, int64_t y, int64_t z, uint64_t* key) {
  if (x < -kVoxelCoordLimit || x >= kVoxelCoordLimit || y < -kVoxelCoordLimit ||
      y >= kVoxelCoordLimit || z < -kVoxelCoordLimit || z >= kVoxelCoordLimit) {
    return false;
  }
  *key = (static_cast<uint64_t>(x + kVoxelCoordLimit) << 42) |
         (static_cast<uint64_t>(y + kVoxelCoordLimit) << 21) |
         static_cast<uint64_t>(z + kVoxelCoordLimit);
  return true;
}

inline VoxelCoord unpackVoxelKey(uint64_t key) {
  constexpr uint64_t kMask = (1u << 21) - 1;
  VoxelCoord c;
  c.x = static_cast<int32_t>((key >> 42) & kMask) - kVoxelCoordLimit;
  c.y = static_cast<int32_t>((key >> 21) & kMask) - kVoxelCoordLimit;
  c.z = static_cast<int32_t>(key & kMask) - kVoxelCoordLimit;
  return c;
}

/**
 * Voxel coordinates of `p` for voxels of 1 / `inverse_size` metres. False for NaN/Inf or
 * out-of-range points, which callers skip (and count) instead of hashing garbage.
 */
inline bool voxelCoordOf(const Eigen::Vector3d& p, double inverse_size, int64_t coord[3]) {
  for (int axis = 0; axis < 3; ++axis) {
    const double scaled = p[axis] * inverse_size;
    // The negated comparison also rejects NaN.
    if (!(std::abs(scaled) < static_cast<double>(kVoxelCoordLimit))) return false;
    coord[axis] = static_cast<int64_t>(std::floor(scaled));
  }
  return true;
}

/**
 * Maps 63-bit voxel keys to dense int32 indices. Linear probing with Fibonacci hashing at a
 * load factor <= 1/2: neighbouring voxels spread over the table and a miss costs ~1.5 probes.
 * No erase: owners keep emptied entries and compact when worthwhile.
 */
class VoxelHashIndex {
 public:
  static constexpr int32_t kNotFound = -1;

  VoxelHashIndex() { allocate(16); }

  /** Removes every entry but keeps the capacity (no reallocation for scratch use). */
  void clear() {
    for (Slot& slot : slots_) slot.key = kEmptyKey;
    size_ = 0;
  }

  void reserve(size_t entries) {
    if (entries * 2 > slots_.size()) rehash(entries * 2);
  }

  size_t size() const { return size_; }

  int32_t find(uint64_t key) const {
    for (uint64_t i = bucketOf(key);; i = (i + 1) & mask_) {
      const Slot& slot = slots_[i];
      if (slot.key == key) return slot.index;
      if (slot.key == kEmptyKey) return kNotFound;
    }
  }

  /** The index stored for `key`; stores `new_index` first if the key is absent. */
  int32_t findOrInsert(uint64_t key, int32_t new_index, bool* inserted) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    for (uint64_t i = bucketOf(key);; i = (i + 1) & mask_) {
      Slot& slot = slots_[i];
      if (slot.key == key) {
        *inserted = false;
        return slot.index;
      }
      if (slot.key == kEmptyKey) {
        slot.key = key;
        slot.index = new_index;
        ++size_;
        *inserted = true;
        return new_index;
      }
    }
  }

 private:
  struct Slot {
    uint64_t key;
    int32_t index;
  };
  static constexpr uint64_t kEmptyKey = ~0ull;  // packed keys use 63 bits: never a real key

  uint64_t bucketOf(uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> shift_; }

  void allocate(size_t capacity) {
    size_t power = 16;
    int bits = 4;
    while (power < capacity) {
      power <<= 1;
      ++bits;
    }
    slots_.assign(power, Slot{kEmptyKey, kNotFound});
    mask_ = power - 1;
    shift_ = 64 - bits;
    size_ = 0;
  }

  void rehash(size_t capacity) {
    std::vector<Slot> old;
    old.swap(slots_);
    allocate(capacity);
    for (const Slot& slot : old) {
      if (slot.key == kEmptyKey) continue;
      bool inserted = false;
      findOrInsert(slot.key, slot.index, &inserted);
    }
  }

  std::vector<Slot> slots_;
  uint64_t mask_ = 0;
  int shift_ = 60;
  size_t size_ = 0;
};

}  // namespace ins_ndt_fdie
