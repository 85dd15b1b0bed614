#include "skeleton/grid_voronoi.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <tuple>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace skelgraph::detail {

namespace {

// Visited flags, one bit per cell, padded by one z-layer and a word on both sides so that
// the 3x3x3 block of any cell can be read without bounds checks.
class VisitedBits {
 public:
  VisitedBits(std::size_t cells, std::size_t pad)
      : pad_(pad), words_((cells + 2 * pad + 127) / 64, 0) {}
  bool testAndSet(std::size_t cell) {
    const std::size_t p = cell + pad_;
    std::uint64_t& word = words_[p >> 6];
    const std::uint64_t bit = std::uint64_t(1) << (p & 63);
    const bool was = (word & bit) != 0;
    word |= bit;
    return was;
  }
  /// Bits of cells first - 1, first, first + 1 (bit 0 first - 1). `first` may be any cell
  /// index displaced by at most the padding.
  std::uint32_t threeAt(std::ptrdiff_t first) const {
    const std::size_t p = std::size_t(std::ptrdiff_t(pad_) + first - 1);
    const std::size_t w = p >> 6, s = p & 63;
    // (next << 1) << (63 - s): the next word's low bits above the first word's, no branch.
    const std::uint64_t bits = (words_[w] >> s) | ((words_[w + 1] << 1) << (63 - s));
    return std::uint32_t(bits & 7);
  }

 private:
  std::size_t pad_;
  std::vector<std::uint64_t> words_;
};

}  // namespace

GridVoronoi::GridVoronoi(const plan::OccupancyGrid& grid,
                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources)
    : grid_(grid), label_(grid.cellCount(), kNone), depth_(grid.cellCount(), 0) {
  const auto& dims = grid.dims();
  const auto nx = std::ptrdiff_t(dims[0]), nxy = std::ptrdiff_t(dims[0] * dims[1]);
  VisitedBits visited(grid.cellCount(), std::size_t(nxy + nx + 64));
  // Row (dy, dz) of the 3x3x3 block starts `row_offset` from the cell; its three cells are
  // the block bits 3 j .. 3 j + 2 with j = (dy + 1) + 3 (dz + 1), the moves' order.
  std::array<std::ptrdiff_t, 9> row_offset{};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      row_offset[std::size_t((dy + 1) + 3 * (dz + 1))] = dy * nx + dz * nxy;
  std::array<std::ptrdiff_t, 26> offset{};
  for (std::size_t k = 0; k < offset.size(); ++k) offset[k] = grid.moveOffset(k);

  std::vector<std::uint32_t> queue;
  queue.reserve(grid.freeCount());
  for (const auto& [cell, label] : sources) {
    if (!grid.isFree(cell) || visited.testAndSet(cell)) continue;
    label_[cell] = label;
    queue.push_back(cell);
  }
  // The same search as visiting the open moves one by one (same order, same labels), but
  // the visited flags of all 26 neighbours are read as 9 triples of bits, so only the moves
  // to unvisited cells (about one per cell) are taken one by one.
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t cell = queue[head];
    std::uint32_t block = 0;
    for (std::size_t j = 0; j < 9; ++j)
      block |= visited.threeAt(std::ptrdiff_t(cell) + row_offset[j]) << (3 * j);
    const std::uint32_t seen = (block & 0x1fffu) | ((block >> 14) << 13);  // drop the centre
    std::uint32_t fresh = grid.openMoves(cell) & ~seen;
    if (fresh == 0) continue;
    const std::uint32_t own = label_[cell], next_depth = depth_[cell] + 1;
    for (; fresh != 0; fresh &= fresh - 1) {
      const auto next =
          std::size_t(std::ptrdiff_t(cell) + offset[std::size_t(std::countr_zero(fresh))]);
      visited.testAndSet(next);
      label_[next] = own;
      depth_[next] = next_depth;
      queue.push_back(std::uint32_t(next));
    }
  }

  // Meetings: every open pair of neighbouring cells is seen once, from its lower cell, as
  // a difference between a row of labels and the same row shifted by a forward move (a
  // streaming comparison; the rare differences are then checked). The cells reached are
  // closed under open moves (the search took them all), so both cells of an open pair
  // carry labels.
  // Per lower label, the higher labels it meets and where their meeting is kept: a region
  // touches a handful of others, so a short scan beats hashing the ~400 k touching pairs.
  std::uint32_t labels = 0;
  for (const auto& source : sources) labels = std::max(labels, source.second + 1);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> met(labels);
  const std::size_t cells = label_.size();
  const std::uint32_t* label = label_.data();
  const std::uint32_t* open = grid.openMovesData();
  std::uint32_t last_a = kNone, last_b = kNone;
  std::size_t last = 0;
  for (std::size_t row = 0; row < cells; row += dims[0]) {
    for (std::uint32_t moves = grid.forwardMoves(); moves != 0; moves &= moves - 1) {
      const auto k = std::size_t(std::countr_zero(moves));
      const auto off = std::size_t(offset[k]);
      if (row + off >= cells) continue;
      const std::size_t end = std::min(row + dims[0], cells - off);
      // An open move from `cell` between different labels (a labelled cell's open moves
      // lead to labelled cells, so neither is kNone).
      const auto meet = [&](std::size_t cell) {
        const std::uint32_t own = label[cell], other = label[cell + off];
        const std::uint32_t steps = depth_[cell] + depth_[cell + off] + 1;
        const auto here = std::uint32_t(cell), there = std::uint32_t(cell + off);
        const Meeting m = own < other ? Meeting{steps, own, other, here, there}
                                      : Meeting{steps, other, own, there, here};
        // Runs of cells meet the same pair: look it up once per run.
        if (m.a != last_a || m.b != last_b) {
          last_a = m.a;
          last_b = m.b;
          auto& known = met[m.a];
          const auto it = std::find_if(known.begin(), known.end(),
                                       [&](const auto& e) { return e.first == m.b; });
          if (it == known.end()) {
            last = meetings_.size();
            known.emplace_back(m.b, std::uint32_t(last));
            meetings_.push_back(m);
            return;
          }
          last = it->second;
        }
        if (m.steps < meetings_[last].steps) meetings_[last] = m;  // among equals: the first
      };
      // Four at a time: in almost every block each open move joins equal labels, decided
      // by one test (a closed move, as into a wall, counts as equal).
      std::size_t cell = row;
#if defined(__SSE2__)
      const __m128i bit = _mm_set1_epi32(int(1u << k)), zero = _mm_setzero_si128();
      for (; cell + 4 <= end; cell += 4) {
        const auto* here = reinterpret_cast<const __m128i*>(label + cell);
        const auto* there = reinterpret_cast<const __m128i*>(label + cell + off);
        const auto* moves_here = reinterpret_cast<const __m128i*>(open + cell);
        const __m128i same = _mm_cmpeq_epi32(_mm_loadu_si128(here), _mm_loadu_si128(there));
        const __m128i closed =
            _mm_cmpeq_epi32(_mm_and_si128(_mm_loadu_si128(moves_here), bit), zero);
        auto lanes = unsigned(~_mm_movemask_ps(_mm_castsi128_ps(_mm_or_si128(same, closed)))) & 15u;
        for (; lanes != 0; lanes &= lanes - 1) meet(cell + std::size_t(std::countr_zero(lanes)));
      }
#endif
      for (; cell < end; ++cell) {
        if (label[cell] != label[cell + off] && ((open[cell] >> k) & 1u) != 0) meet(cell);
      }
    }
  }
  std::sort(meetings_.begin(), meetings_.end(), [](const Meeting& x, const Meeting& y) {
    return std::tie(x.steps, x.a, x.b) < std::tie(y.steps, y.a, y.b);
  });
}

std::vector<std::uint32_t> GridVoronoi::pathToSource(std::uint32_t cell) const {
  std::vector<std::uint32_t> path{cell};
  const std::uint32_t own = label_[cell];
  while (depth_[cell] > 0) {
    const std::uint32_t want = depth_[cell] - 1;
    std::uint32_t next = kNone;
    grid_.forEachNeighbour(cell, [&](std::size_t n) {
      if (next == kNone && label_[n] == own && depth_[n] == want) next = std::uint32_t(n);
    });
    // The cell that labelled this one is such a neighbour (moves are symmetric), so the
    // search always finds one.
    cell = next;
    path.push_back(cell);
  }
  return path;
}

}  // namespace skelgraph::detail
