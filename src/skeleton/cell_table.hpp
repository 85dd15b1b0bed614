#pragma once
// Lists of ids per cell of a uniform grid, as the polyhedron store needs them: cells inside
// a box known in advance (where all the polyhedra of a build lie) in a flat array, any
// other cell in a hash map. A ray walks ~10 cells, and the flat lookup is an index where a
// hash lookup cost a fifth of a ray's polyhedron test.
//
// Each cell's ids sit in a chain of 64-byte chunks taken from one pool, in the order they
// were appended: a polyhedron registers each triangle in every cell its box meets, and a
// vector per cell spent its time growing (a reallocation and a copy at every doubling).

#include "skelgraph/types.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace skelgraph::detail {

class CellTable {
  static constexpr std::uint32_t kNoChunk = 0xffffffffu;
  static constexpr std::uint32_t kChunkIds = 15;
  struct Chunk {
    std::array<std::uint32_t, kChunkIds> ids;
    std::uint32_t next = kNoChunk;
  };
  struct List {
    std::uint32_t head = kNoChunk, tail = kNoChunk;
    std::uint32_t tail_count = 0;  ///< ids in the tail chunk; the others are full
  };

 public:
  /// The ids of one cell, in the order they were appended; valid until the next append.
  /// Walked a chunk at a time, with no test per id for the chunk's end (a ray's walk spent a
  /// fifth of its time in an iterator that tested it).
  class Ids {
   public:
    Ids(const Chunk* chunks, const List& list) : chunks_(chunks), list_(list) {}
    /// Whether pred(id) holds for some id, tried in order; stops at the first that does.
    template <class Pred>
    bool any(Pred&& pred) const {
      for (std::uint32_t c = list_.head;; c = chunks_[c].next) {
        const std::uint32_t n = c == list_.tail ? list_.tail_count : kChunkIds;
        for (std::uint32_t i = 0; i < n; ++i)
          if (pred(chunks_[c].ids[i])) return true;
        if (c == list_.tail) return false;
      }
    }
    /// f(id) for each id in order.
    template <class F>
    void forEach(F&& f) const {
      any([&](std::uint32_t id) {
        f(id);
        return false;
      });
    }

   private:
    const Chunk* chunks_;
    List list_;
  };

  /// Cells of `cell_size`; those meeting `dense_region` are kept flat unless that needs more
  /// than `max_dense_cells` cells (a huge map), in which case all cells are hashed.
  CellTable(double cell_size, const std::optional<Aabb>& dense_region,
            std::size_t max_dense_cells = std::size_t(1) << 22) {
    if (!dense_region) return;
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
      lo_[a] = int(std::floor(dense_region->min[a] / cell_size));
      const int hi = int(std::floor(dense_region->max[a] / cell_size));
      dims_[a] = std::size_t(std::max(1, hi - lo_[a] + 1));
      cells *= dims_[a];
    }
    if (cells <= max_dense_cells) {
      dense_.resize(cells);
    } else {
      dims_ = {0, 0, 0};
    }
  }

  /// Room for `ids` appends without the pool growing (a hint).
  void reserve(std::size_t ids) { chunks_.reserve(ids / kChunkIds + 1); }

  void append(int x, int y, int z, std::uint32_t id) {
    if (const auto i = denseIndex(x, y, z)) {
      append(dense_[*i], id);
    } else {
      append(hashed_[key(x, y, z)], id);
    }
  }

  /// The ids of a cell; nullopt when it has none.
  std::optional<Ids> find(int x, int y, int z) const {
    if (const auto i = denseIndex(x, y, z)) {
      if (dense_[*i].head == kNoChunk) return std::nullopt;
      return Ids(chunks_.data(), dense_[*i]);
    }
    if (hashed_.empty()) return std::nullopt;
    const auto it = hashed_.find(key(x, y, z));
    if (it == hashed_.end()) return std::nullopt;
    return Ids(chunks_.data(), it->second);
  }

 private:
  void append(List& list, std::uint32_t id) {
    if (list.head == kNoChunk || list.tail_count == kChunkIds) {
      const auto fresh = std::uint32_t(chunks_.size());
      chunks_.emplace_back();
      if (list.head == kNoChunk) {
        list.head = fresh;
      } else {
        chunks_[list.tail].next = fresh;
      }
      list.tail = fresh;
      list.tail_count = 0;
    }
    chunks_[list.tail].ids[list.tail_count++] = id;
  }

  std::optional<std::size_t> denseIndex(int x, int y, int z) const {
    const long dx = long(x) - lo_[0], dy = long(y) - lo_[1], dz = long(z) - lo_[2];
    if (dx < 0 || dy < 0 || dz < 0 || std::size_t(dx) >= dims_[0] || std::size_t(dy) >= dims_[1] ||
        std::size_t(dz) >= dims_[2]) {
      return std::nullopt;
    }
    return std::size_t(dx) + dims_[0] * (std::size_t(dy) + dims_[1] * std::size_t(dz));
  }
  static std::int64_t key(int x, int y, int z) {
    // 21 bits per axis: +-1M cells, i.e. +-1000 km at 1 m cells.
    constexpr std::int64_t mask = (1 << 21) - 1;
    return ((std::int64_t(x) & mask) << 42) | ((std::int64_t(y) & mask) << 21) |
           (std::int64_t(z) & mask);
  }

  std::array<int, 3> lo_{};
  std::array<std::size_t, 3> dims_{};
  std::vector<Chunk> chunks_;
  std::vector<List> dense_;
  std::unordered_map<std::int64_t, List> hashed_;
};

}  // namespace skelgraph::detail
