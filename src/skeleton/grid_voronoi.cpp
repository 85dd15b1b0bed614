#include "skeleton/grid_voronoi.hpp"

#include "map/cell_bits.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <tuple>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace skelgraph::detail {

GridVoronoi::GridVoronoi(const plan::OccupancyGrid& grid,
                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources)
    : label_(grid.cellCount(), kNone),
      step_(std::make_unique_for_overwrite<Step[]>(grid.cellCount())) {
  const auto& dims = grid.dims();
  const auto nx = std::ptrdiff_t(dims[0]), nxy = std::ptrdiff_t(dims[0] * dims[1]);
  plan::CellBits visited(grid.cellCount(), std::size_t(nxy + nx + 64));
  // Row (dy, dz) of the 3x3x3 block starts `row_offset` from the cell; its three cells are
  // the block bits 3 j .. 3 j + 2 with j = (dy + 1) + 3 (dz + 1), the moves' order.
  std::array<std::ptrdiff_t, 9> row_offset{};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      row_offset[std::size_t((dy + 1) + 3 * (dz + 1))] = dy * nx + dz * nxy;
  std::array<std::ptrdiff_t, 26> offset{};
  for (std::size_t k = 0; k < offset.size(); ++k) offset[k] = grid.moveOffset(k);

  std::vector<std::uint32_t>& queue = queue_;
  queue.reserve(grid.freeCount());
  for (const auto& [cell, label] : sources) {
    if (!grid.isFree(cell) || visited.testAndSet(cell)) continue;
    label_[cell] = label;
    const auto order = std::uint32_t(queue.size());
    step_[cell] = Step{0, order, order};
    queue.push_back(cell);
  }
  // The same search as visiting the open moves one by one (same order, same labels), but
  // the visited flags of all 26 neighbours are read as 9 triples of bits, so only the moves
  // to unvisited cells (about one per cell) are taken one by one.
  const std::uint32_t* open = grid.openMovesData();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t cell = queue[head];
    // The queue jumps through memory: fetch the masks of cells a little ahead.
    if (head + 16 < queue.size()) __builtin_prefetch(open + queue[head + 16]);
    std::uint32_t block = 0;
    for (std::size_t j = 0; j < 9; ++j)
      block |= visited.threeAt(std::ptrdiff_t(cell) + row_offset[j]) << (3 * j);
    const std::uint32_t seen = (block & 0x1fffu) | ((block >> 14) << 13);  // drop the centre
    std::uint32_t fresh = open[cell] & ~seen;
    if (fresh == 0) continue;
    const std::uint32_t own = label_[cell], next_depth = step_[cell].depth + 1;
    const auto parent_order = std::uint32_t(head);
    for (; fresh != 0; fresh &= fresh - 1) {
      const auto next =
          std::size_t(std::ptrdiff_t(cell) + offset[std::size_t(std::countr_zero(fresh))]);
      visited.testAndSet(next);
      label_[next] = own;
      step_[next] = Step{next_depth, std::uint32_t(queue.size()), parent_order};
      queue.push_back(std::uint32_t(next));
    }
  }
  // When a search that looked for meetings while running would first see the open pair
  // (cell, cell + offset of move k): taking a cell from the queue, it sees a neighbour of
  // another region when that neighbour was labelled before (by a cell taken earlier, or as
  // a source), moves in their order; the key orders these events.
  const auto labelled_before = [](const Step& x, std::uint32_t at) {
    return x.parent_order == x.order || x.parent_order < at;
  };
  const auto first_seen = [&](const Step& c, const Step& n, std::size_t k) {
    std::uint64_t key = ~std::uint64_t(0);
    if (labelled_before(n, c.order)) key = std::uint64_t(c.order) << 5 | k;
    if (labelled_before(c, n.order)) key = std::min(key, std::uint64_t(n.order) << 5 | (25 - k));
    return key;  // the move back from n is 25 - k (the moves are in lexicographic order)
  };
  std::vector<std::uint64_t> seen_at;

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
        const Step& step_here = step_[cell];
        const Step& step_there = step_[cell + off];
        const std::uint32_t steps = step_here.depth + step_there.depth + 1;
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
            seen_at.push_back(first_seen(step_here, step_there, k));
            return;
          }
          last = it->second;
        }
        if (m.steps > meetings_[last].steps) return;
        const std::uint64_t key = first_seen(step_here, step_there, k);
        if (m.steps < meetings_[last].steps || key < seen_at[last]) {
          meetings_[last] = m;
          seen_at[last] = key;
        }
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
  for (const Step* step = &step_[cell]; step->parent_order != step->order;
       step = &step_[path.back()]) {
    path.push_back(queue_[step->parent_order]);
  }
  return path;
}

}  // namespace skelgraph::detail
