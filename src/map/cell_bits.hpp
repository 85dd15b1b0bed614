#pragma once
// Flags of grid cells, one bit per cell (visited by a search, holding a target): a search
// over a grid of 500 k cells keeps them in 64 KB (cache-resident) where a byte or a parent
// index per cell does not, and reads the flags of three cells in a row at once.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace skelgraph::map_detail {

/// Bits of cells first .. first + count - 1 (count 1..64) in bits of freeBits()' layout, bit
/// i for cell first + i; the higher bits are zero.
inline std::uint64_t cellBitsAt(const std::vector<std::uint64_t>& bits, std::size_t first,
                                std::size_t count) {
  assert(count >= 1 && count <= 64);
  const std::size_t w = first >> 6, s = first & 63;
  std::uint64_t out = bits[w] >> s;
  if (s != 0 && s + count > 64) out |= bits[w + 1] << (64 - s);
  return count == 64 ? out : out & ((std::uint64_t(1) << count) - 1);
}

/// Clears the cells first .. first + count - 1 (count 1..64) whose bit is set in `which`
/// (bit i: cell first + i).
inline void clearCellBits(std::vector<std::uint64_t>& bits, std::size_t first, std::size_t count,
                          std::uint64_t which) {
  assert(count >= 1 && count <= 64);
  if (count < 64) which &= (std::uint64_t(1) << count) - 1;
  const std::size_t w = first >> 6, s = first & 63;
  bits[w] &= ~(which << s);
  if (s != 0 && s + count > 64) bits[w + 1] &= ~(which >> (64 - s));
}

/// One bit per cell of a grid with `pad` cells of padding on both sides; with pad at least
/// one z-layer, one row and 64 (nx ny + nx + 64), the 3x3x3 block of any cell can be read
/// without bounds checks.
class CellBits {
 public:
  CellBits(std::size_t cells, std::size_t pad)
      : pad_(pad), words_((cells + 2 * pad + 127) / 64, 0) {}
  bool testAndSet(std::size_t cell) {
    const std::size_t p = cell + pad_;
    std::uint64_t& word = words_[p >> 6];
    const std::uint64_t bit = std::uint64_t(1) << (p & 63);
    const bool was = (word & bit) != 0;
    word |= bit;
    return was;
  }
  void clear(std::size_t cell) {
    const std::size_t p = cell + pad_;
    words_[p >> 6] &= ~(std::uint64_t(1) << (p & 63));
  }
  /// Sets the cells first .. first + 63 whose bit is set in `bits` (bit i: cell first + i).
  void setCells(std::size_t first, std::uint64_t bits) {
    if (bits == 0) return;
    const std::size_t p = first + pad_;
    const std::size_t w = p >> 6, s = p & 63;
    words_[w] |= bits << s;
    if (s != 0) words_[w + 1] |= bits >> (64 - s);
  }
  /// Sets the cells whose bit is set in `free` but not in `passable` (freeBits()' layout):
  /// the free cells a search restricted to `passable` must take as already visited.
  void setLeftOut(const std::vector<std::uint64_t>& free,
                  const std::vector<std::uint64_t>& passable) {
    for (std::size_t w = 0; w < free.size(); ++w) setCells(64 * w, free[w] & ~passable[w]);
  }
  bool test(std::ptrdiff_t cell) const {
    const std::size_t p = std::size_t(std::ptrdiff_t(pad_) + cell);
    return ((words_[p >> 6] >> (p & 63)) & 1u) != 0;
  }
  /// Bits of cells first - 1, first, first + 1 (bit 0 first - 1). `first` may be any cell
  /// index displaced by at most the padding.
  std::uint32_t threeAt(std::ptrdiff_t first) const {
    const std::size_t p = std::size_t(std::ptrdiff_t(pad_) + first - 1);
    const std::size_t w = p >> 6, s = p & 63;
    // Within one word but for 2 of 64 places (a branch taken that rarely is predicted).
    if (s <= 61) return std::uint32_t((words_[w] >> s) & 7);
    // (next << 1) << (63 - s): the next word's low bits above the first word's.
    const std::uint64_t bits = (words_[w] >> s) | ((words_[w + 1] << 1) << (63 - s));
    return std::uint32_t(bits & 7);
  }

 private:
  std::size_t pad_;
  std::vector<std::uint64_t> words_;
};

}  // namespace skelgraph::map_detail
