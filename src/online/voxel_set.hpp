#pragma once
// The cells of a voxel grid that hold a point. A scan's points come in sweeps, one beside
// the next, so the cells are kept in bricks of 8x8x8, one bit a cell: the brick of the last
// point asked is remembered, and most points fall in it; a set keyed by cell spent most of a
// small update's time waiting on memory, one miss a point.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

namespace skelgraph::detail {

class VoxelSet {
 public:
  using Key = std::array<std::int64_t, 3>;

  /// Adds the cell; true if it was not held yet.
  bool insert(const Key& key) {
    Key brick{};
    for (std::size_t a = 0; a < 3; ++a) {
      brick[a] = key[a] >> kBrickBits;  // floor division, negative cells too
      if (brick[a] < -kBrickReach || brick[a] >= kBrickReach) return far_.insert(key).second;
    }
    const std::uint64_t packed = pack(brick);
    if (packed != last_key_) {
      last_brick_ = brickOf(packed);
      last_key_ = packed;
    }
    constexpr std::int64_t kMask = (std::int64_t(1) << kBrickBits) - 1;
    const auto bit = std::size_t((key[0] & kMask) | (key[1] & kMask) << kBrickBits |
                                 (key[2] & kMask) << (2 * kBrickBits));
    std::uint64_t& word = bits_[last_brick_ * kWords + bit / 64];
    const std::uint64_t mask = std::uint64_t(1) << (bit % 64);
    if (word & mask) return false;
    word |= mask;
    ++size_;
    return true;
  }
  std::size_t size() const { return size_ + far_.size(); }

 private:
  static constexpr int kBrickBits = 3;                        // 8 cells a side
  static constexpr std::size_t kWords = 512 / 64;             // one bit a cell
  static constexpr std::int64_t kBrickReach = 1 << 20;        // 21 bits a packed coordinate
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);  // no packed key has the top bit

  static std::uint64_t pack(const Key& brick) {
    constexpr std::uint64_t kMask = (std::uint64_t(1) << 21) - 1;
    return (std::uint64_t(brick[0] + kBrickReach) & kMask) |
           (std::uint64_t(brick[1] + kBrickReach) & kMask) << 21 |
           (std::uint64_t(brick[2] + kBrickReach) & kMask) << 42;
  }
  // The top bits of the product (Fibonacci hashing): every bit of the key moves them, where
  // low bits would leave out z (the high third of the key).
  static std::size_t slotOf(std::uint64_t packed, std::size_t mask) {
    return std::size_t((packed * 0x9E3779B97F4A7C15ull) >> (64 - std::countr_one(mask)));
  }
  // The brick's number, made (all bits clear) if it is not held yet.
  std::size_t brickOf(std::uint64_t packed) {
    if (2 * (bricks_ + 1) > keys_.size()) grow();
    const std::size_t mask = keys_.size() - 1;
    std::size_t slot = slotOf(packed, mask);
    while (keys_[slot] != kEmpty && keys_[slot] != packed) slot = (slot + 1) & mask;
    if (keys_[slot] == kEmpty) {
      keys_[slot] = packed;
      numbers_[slot] = bricks_++;
      bits_.resize(bits_.size() + kWords, 0);
    }
    return numbers_[slot];
  }
  void grow() {
    std::vector<std::uint64_t> keys(keys_.empty() ? 1024 : 2 * keys_.size(), kEmpty);
    std::vector<std::size_t> numbers(keys.size());
    const std::size_t mask = keys.size() - 1;
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (keys_[i] == kEmpty) continue;
      std::size_t slot = slotOf(keys_[i], mask);
      while (keys[slot] != kEmpty) slot = (slot + 1) & mask;
      keys[slot] = keys_[i];
      numbers[slot] = numbers_[i];
    }
    keys_.swap(keys);
    numbers_.swap(numbers);
  }

  std::vector<std::uint64_t> keys_;   // packed brick keys, kEmpty where none
  std::vector<std::size_t> numbers_;  // the brick's number, beside its key
  std::vector<std::uint64_t> bits_;   // kWords a brick
  std::size_t bricks_ = 0;
  std::uint64_t last_key_ = kEmpty;
  std::size_t last_brick_ = 0;
  std::size_t size_ = 0;
  std::set<Key> far_;  // cells beyond the packed reach, rare: kept apart
};

}  // namespace skelgraph::detail
