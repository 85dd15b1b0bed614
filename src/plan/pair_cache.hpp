#pragma once
// A small memo of yes/no answers per ordered pair of vertex ids (open addressing).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace skelgraph::plan {

/// Remembers one bool per ordered pair (a, b). Starts over once it holds max_entries, so its
/// memory stays bounded (9 bytes a slot, at most 4 slots an entry).
class PairCache {
 public:
  explicit PairCache(std::size_t max_entries = std::size_t(1) << 20) : max_entries_(max_entries) {}

  std::optional<bool> find(std::uint32_t a, std::uint32_t b) const {
    if (keys_.empty()) return std::nullopt;
    const std::uint64_t key = pack(a, b);
    for (std::size_t i = slot(key);; i = (i + 1) & (keys_.size() - 1)) {
      if (keys_[i] == key) return values_[i] != 0;
      if (keys_[i] == kEmpty) return std::nullopt;
    }
  }

  void insert(std::uint32_t a, std::uint32_t b, bool value) {
    if (size_ >= max_entries_) clear();
    if (2 * (size_ + 1) > keys_.size()) grow();
    const std::uint64_t key = pack(a, b);
    for (std::size_t i = slot(key);; i = (i + 1) & (keys_.size() - 1)) {
      if (keys_[i] == key) {
        values_[i] = value ? 1 : 0;
        return;
      }
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        values_[i] = value ? 1 : 0;
        ++size_;
        return;
      }
    }
  }

  std::size_t size() const { return size_; }

  void clear() {
    keys_.clear();
    values_.clear();
    size_ = 0;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);  // the pair (2^32-1, 2^32-1)
  static std::uint64_t pack(std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(a) << 32) | b;
  }
  std::size_t slot(std::uint64_t key) const {
    // Fibonacci hashing: the top bits of key * 2^64 / phi.
    return std::size_t((key * 0x9e3779b97f4a7c15ull) >> shift_);
  }
  void grow() {
    std::vector<std::uint64_t> keys;
    std::vector<std::uint8_t> values;
    keys.swap(keys_);
    values.swap(values_);
    const std::size_t capacity = keys.empty() ? 64 : 2 * keys.size();
    keys_.assign(capacity, kEmpty);
    values_.assign(capacity, 0);
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    size_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] != kEmpty)
        insert(std::uint32_t(keys[i] >> 32), std::uint32_t(keys[i]), values[i] != 0);
    }
  }

  std::size_t max_entries_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint8_t> values_;
  std::size_t size_ = 0;
  int shift_ = 64;
};

}  // namespace skelgraph::plan
