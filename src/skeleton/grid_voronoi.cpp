#include "skeleton/grid_voronoi.hpp"

#include "map/cell_bits.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <exception>
#include <tuple>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace skelgraph::detail {

namespace {

// Where each touching pair of regions keeps its meeting: open addressing on the pair, at most
// half full. The scan looks a pair up at every change of pair along a row (~260 k times on
// the 60 m maze), where a search through the lower label's list took 10 % longer.
class PairIndex {
 public:
  /// The value stored for (a, b), or `value` stored now (second: true) if there was none.
  std::pair<std::uint32_t, bool> findOrAdd(std::uint32_t a, std::uint32_t b, std::uint32_t value) {
    const std::uint64_t key = std::uint64_t(a) << 32 | b;
    std::size_t slot = find(key);
    if (slots_[slot].key == key) return {slots_[slot].value, false};
    slots_[slot] = {key, value};
    if (2 * ++size_ > slots_.size()) grow();
    return {value, true};
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);  // labels are below kNone
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t value = 0;
  };
  std::size_t find(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t slot = std::size_t((key * 0x9E3779B97F4A7C15ull) >> 32) & mask;
    while (slots_[slot].key != kEmpty && slots_[slot].key != key) slot = (slot + 1) & mask;
    return slot;
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Slot& e : old)
      if (e.key != kEmpty) slots_[find(e.key)] = e;
  }
  std::vector<Slot> slots_ = std::vector<Slot>(4096);
  std::size_t size_ = 0;
};

}  // namespace

GridVoronoi::GridVoronoi(const map_detail::OccupancyGrid& grid,
                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources,
                         WorkerPool* pool, const std::vector<std::uint64_t>* passable)
    : label_(grid.cellCount(), kNone),
      step_(map_detail::HugePageAllocator<Step>().allocate(grid.cellCount()),
            StepsDeleter{grid.cellCount()}) {
  const auto& dims = grid.dims();
  const auto nx = std::ptrdiff_t(dims[0]), nxy = std::ptrdiff_t(dims[0] * dims[1]);
  map_detail::CellBits visited(grid.cellCount(), std::size_t(nxy + nx + 64));
  // Cells left out count as visited from the start: never labelled, never a meeting.
  if (passable != nullptr) visited.setLeftOut(grid.freeBits(), *passable);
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
  // The queue holds the cells by depth (a breadth-first search): counting where each depth's
  // cells end gives a cell's depth without reading its record.
  std::uint32_t depth = 0;
  std::size_t depth_end = queue.size();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    if (head == depth_end) {
      ++depth;
      depth_end = queue.size();
    }
    const std::uint32_t cell = queue[head];
    // The queue jumps through memory: fetch the masks of cells a little ahead.
    if (head + 16 < queue.size()) __builtin_prefetch(open + queue[head + 16]);
    std::uint32_t block = 0;
    for (std::size_t j = 0; j < 9; ++j)
      block |= visited.threeAt(std::ptrdiff_t(cell) + row_offset[j]) << (3 * j);
    const std::uint32_t seen = (block & 0x1fffu) | ((block >> 14) << 13);  // drop the centre
    std::uint32_t fresh = open[cell] & ~seen;
    if (fresh == 0) continue;
    const std::uint32_t own = label_[cell], next_depth = depth + 1;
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

  // Meetings: every open pair of neighbouring cells is seen once, from its lower cell, as
  // a difference between the labels of a cell and of its neighbour by a forward move (a
  // streaming comparison; the rare differences are then checked). The cells reached are
  // closed under open moves (the search took them all), so both cells of an open pair
  // carry labels, but for the cells `passable` leaves out, which meet nothing. What a pair keeps is
  // the least (steps, first seen) over its meetings (no two meetings are first seen alike), so the
  // order in which cells are compared does not matter: the cells go in linear passes over ranges of
  // the grid (an open move never wraps past a row's end, as it leads to a cell that is free), four
  // at a time, all forward moves at once; with workers, the ranges in parallel, their pairs merged
  // in range order.
  const std::size_t cells = label_.size();
  const std::uint32_t* label = label_.data();
  const std::uint32_t forward = grid.forwardMoves();
  // The cells from which every forward move stays inside the grid (a vector load each).
  std::size_t max_forward = 0;
  for (std::uint32_t moves = forward; moves != 0; moves &= moves - 1)
    max_forward = std::max(max_forward, std::size_t(offset[std::size_t(std::countr_zero(moves))]));
  const std::size_t bulk_end = cells > max_forward ? cells - max_forward : 0;
  std::array<std::size_t, 13> forward_move{};
  std::size_t forward_count = 0;
  for (std::uint32_t moves = forward; moves != 0 && forward_count < forward_move.size();
       moves &= moves - 1)
    forward_move[forward_count++] = std::size_t(std::countr_zero(moves));

  struct Found {
    std::vector<Meeting> meetings;
    std::vector<std::uint64_t> seen_at;  ///< first seen, per meeting
    PairIndex index;
  };
  // Meeting `index` of a part becomes m where m is less in (steps, first seen).
  const auto keep_less = [](Found& found, std::size_t index, const Meeting& m, std::uint64_t key) {
    if (m.steps < found.meetings[index].steps ||
        (m.steps == found.meetings[index].steps && key < found.seen_at[index])) {
      found.meetings[index] = m;
      found.seen_at[index] = key;
    }
  };
  // The pair's place among a part's meetings, m added there if the pair had none (second:
  // true).
  const auto place = [](Found& found, const Meeting& m, std::uint64_t key) {
    const auto [index, added] =
        found.index.findOrAdd(m.a, m.b, std::uint32_t(found.meetings.size()));
    if (added) {
      found.meetings.push_back(m);
      found.seen_at.push_back(key);
    }
    return std::pair<std::size_t, bool>(index, added);
  };
  // Whether `passable` leaves out all of the `count` cells from `first`.
  const auto left_out = [passable](std::size_t first, std::size_t count) {
    return passable != nullptr && map_detail::cellBitsAt(*passable, first, count) == 0;
  };
  const auto scan = [&](std::size_t begin, std::size_t end, Found& found) {
    std::uint32_t last_a = kNone, last_b = kNone;
    std::size_t last = 0;
    // An open move k from `cell` between different labels (neither is kNone).
    const auto meet = [&](std::size_t cell, std::size_t k) {
      const std::size_t off = std::size_t(offset[k]);
      const std::uint32_t own = label[cell], other = label[cell + off];
      // Beside a cell left out (passable): no meeting, and no record to read there.
      if (own == kNone || other == kNone) return;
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
        const std::uint64_t key = first_seen(step_here, step_there, k);
        const auto [index, added] = place(found, m, key);
        last = index;
        if (!added) keep_less(found, index, m, key);
        return;
      }
      // Most meetings of a pair take more steps: decided before their key is computed.
      if (m.steps > found.meetings[last].steps) return;
      keep_less(found, last, m, first_seen(step_here, step_there, k));
    };
    std::size_t cell = begin;
#if defined(__SSE2__)
    if (forward_count == 13) {
      const __m128i zero = _mm_setzero_si128();
      for (const std::size_t simd_end = std::min(end, bulk_end); cell + 4 <= simd_end; cell += 4) {
        // Four cells `passable` leaves out meet nothing (no label).
        if (left_out(cell, 4)) continue;
        const __m128i moves = _mm_loadu_si128(reinterpret_cast<const __m128i*>(open + cell));
        // Four cells without open moves (obstacles, the planes' layers) meet nothing.
        if (_mm_movemask_epi8(_mm_cmpeq_epi32(moves, zero)) == 0xffff) continue;
        const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(label + cell));
        // Per lane, the open forward moves to another label (a closed move, as into a wall,
        // counts as equal).
        __m128i differing = zero;
        for (std::size_t m = 0; m < 13; ++m) {
          const std::size_t k = forward_move[m];
          const __m128i there = _mm_loadu_si128(
              reinterpret_cast<const __m128i*>(label + cell + std::size_t(offset[k])));
          const __m128i other =
              _mm_andnot_si128(_mm_cmpeq_epi32(here, there), _mm_set1_epi32(int(1u << k)));
          differing = _mm_or_si128(differing, other);
        }
        differing = _mm_and_si128(differing, moves);
        if (_mm_movemask_epi8(_mm_cmpeq_epi32(differing, zero)) == 0xffff) continue;
        alignas(16) std::uint32_t lanes[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lanes), differing);
        for (std::size_t lane = 0; lane < 4; ++lane)
          for (std::uint32_t bits = lanes[lane]; bits != 0; bits &= bits - 1)
            meet(cell + lane, std::size_t(std::countr_zero(bits)));
      }
    }
#endif
    for (; cell < end; ++cell) {
      if (left_out(cell, 1)) continue;
      for (std::uint32_t moves = forward & open[cell]; moves != 0; moves &= moves - 1) {
        const auto k = std::size_t(std::countr_zero(moves));
        const std::size_t there = cell + std::size_t(offset[k]);
        if (there < cells && label[cell] != label[there]) meet(cell, k);
      }
    }
  };
  const std::size_t parts = pool && pool->size() > 1 ? 4 * std::size_t(pool->size()) : 1;
  std::vector<Found> found(parts);
  const std::size_t part_cells = (cells + parts - 1) / parts;
  std::vector<std::exception_ptr> failed(parts);  // the pool's jobs must not throw
  const auto scan_parts = [&](std::size_t first, std::size_t last, int) {
    for (std::size_t part = first; part < last; ++part) {
      try {
        scan(std::min(cells, part * part_cells), std::min(cells, (part + 1) * part_cells),
             found[part]);
      } catch (...) {
        failed[part] = std::current_exception();
      }
    }
  };
  if (parts > 1) {
    pool->run(parts, scan_parts, 1);
  } else {
    scan_parts(0, 1, 0);
  }
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  Found& all = found[0];
  for (std::size_t part = 1; part < parts; ++part) {
    for (std::size_t i = 0; i < found[part].meetings.size(); ++i) {
      const Meeting& m = found[part].meetings[i];
      const std::uint64_t key = found[part].seen_at[i];
      if (const auto [index, added] = place(all, m, key); !added) keep_less(all, index, m, key);
    }
  }
  meetings_ = std::move(all.meetings);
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
