#pragma once
// The cells of a voxel grid that hold a point: a set with open addressing in one flat table,
// since every scan asks it once per point and most points fall in cells already held (a
// node-based set spent most of a small update's time on its lookups).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skelgraph::detail {

class VoxelSet {
 public:
  using Key = std::array<std::int64_t, 3>;

  /// Adds the cell; true if it was not held yet.
  bool insert(const Key& key) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t slot = find(key);
    if (used_[slot]) return false;
    used_[slot] = 1;
    slots_[slot] = key;
    ++size_;
    return true;
  }
  std::size_t size() const { return size_; }

 private:
  static std::uint64_t hash(const Key& k) {
    // splitmix64's finaliser over the three cells: well spread for neighbouring cells.
    std::uint64_t h = 0;
    for (std::int64_t c : k) {
      h ^= std::uint64_t(c) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
      h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
      h ^= h >> 31;
    }
    return h;
  }
  std::size_t find(const Key& key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t slot = std::size_t(hash(key)) & mask;
    while (used_[slot] && slots_[slot] != key) slot = (slot + 1) & mask;
    return slot;
  }
  void grow() {
    std::vector<Key> old_slots(slots_.empty() ? 1024 : 2 * slots_.size());
    std::vector<std::uint8_t> old_used(old_slots.size(), 0);
    old_slots.swap(slots_);
    old_used.swap(used_);
    for (std::size_t i = 0; i < old_slots.size(); ++i) {
      if (!old_used[i]) continue;
      const std::size_t slot = find(old_slots[i]);
      used_[slot] = 1;
      slots_[slot] = old_slots[i];
    }
  }

  std::vector<Key> slots_;
  std::vector<std::uint8_t> used_;
  std::size_t size_ = 0;
};

}  // namespace skelgraph::detail
