#pragma once
// Lists of ids per cell of a uniform grid, as the polyhedron store needs them: cells inside
// a box known in advance (where all the polyhedra of a build lie) in a flat array, any
// other cell in a hash map. A ray walks ~10 cells, and the flat lookup is an index where a
// hash lookup cost a fifth of a ray's polyhedron test.

#include "skelgraph/types.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace skelgraph::detail {

class CellTable {
 public:
  using Ids = std::vector<std::uint32_t>;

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

  void append(int x, int y, int z, std::uint32_t id) {
    if (const auto i = denseIndex(x, y, z)) {
      dense_[*i].push_back(id);
    } else {
      hashed_[key(x, y, z)].push_back(id);
    }
  }

  /// The ids of a cell; null when it has none.
  const Ids* find(int x, int y, int z) const {
    if (const auto i = denseIndex(x, y, z)) return dense_[*i].empty() ? nullptr : &dense_[*i];
    if (hashed_.empty()) return nullptr;
    const auto it = hashed_.find(key(x, y, z));
    return it == hashed_.end() ? nullptr : &it->second;
  }

 private:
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
  std::vector<Ids> dense_;
  std::unordered_map<std::int64_t, Ids> hashed_;
};

}  // namespace skelgraph::detail
