#pragma once
// A discrete Voronoi partition of the free cells of an occupancy grid among graph vertices:
// one breadth-first search (26-connected steps) from every vertex's cell at once labels each
// reachable free cell with the vertex that reached it first. Where two regions touch, their
// vertices are neighbours in free space, and the cells back to each vertex are a grid path
// between them. Grid cycle closing reads it.
//
// Layout for speed (the search is the largest grid pass of a build): the search reads a
// bitmap of visited cells (one bit per cell, cache-resident) instead of the labels, and the
// meetings are collected afterwards in one linear pass over the cells and their 13 forward
// neighbours, which streams through memory where the search jumps.

#include "map/huge_page_allocator.hpp"
#include "map/occupancy_grid.hpp"
#include "skeleton/worker_pool.hpp"

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace skelgraph::detail {

class GridVoronoi {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  /// `sources` are (cell, label) pairs; a cell's first pair wins, occupied cells are skipped.
  /// With a pool of workers the meetings are collected in parallel (the same meetings).
  /// With `passable` (freeBits()' layout), only the free cells it holds are partitioned.
  GridVoronoi(const map_detail::OccupancyGrid& grid,
              const std::vector<std::pair<std::uint32_t, std::uint32_t>>& sources,
              WorkerPool* pool = nullptr, const std::vector<std::uint64_t>* passable = nullptr);

  /// Two touching regions: labels a < b, the fewest steps of a grid path between their
  /// sources through the touching cells cell_a (region a) and cell_b (region b).
  struct Meeting {
    std::uint32_t steps, a, b, cell_a, cell_b;
  };
  /// One meeting per touching pair of regions, sorted by steps, then labels: the fewest
  /// steps, and among equals the one a search that looks for meetings while it runs would
  /// see first (the earlier cell taken from the queue, then the earlier move), so that the
  /// cells chosen follow the search rather than the grid's memory order.
  const std::vector<Meeting>& meetings() const { return meetings_; }

  std::uint32_t label(std::uint32_t cell) const { return label_[cell]; }
  /// Steps from the cell's source; only for a labelled cell (label(cell) != kNone).
  std::uint32_t depth(std::uint32_t cell) const { return step_[cell].depth; }

  /// The cells from `cell` back to its region's source cell, both included, along the
  /// search's own steps (each cell to the one that labelled it).
  std::vector<std::uint32_t> pathToSource(std::uint32_t cell) const;

 private:
  /// How the search reached a labelled cell. One record, written once when the cell is
  /// labelled, so the search writes two cache lines per cell (label and record), not one per
  /// field; records of unlabelled cells are never read and stay uninitialised.
  /// The parent is kept by its place in the queue, so the meeting scan learns whether a
  /// cell was labelled before another from the two records it reads anyway.
  struct Step {
    std::uint32_t depth;         ///< steps from the source
    std::uint32_t order;         ///< its place in the search's queue
    std::uint32_t parent_order;  ///< the place of the cell that labelled it (a source: own)
  };
  /// Frees the records (allocated uninitialised, of the grid's size).
  struct StepsDeleter {
    std::size_t count = 0;
    void operator()(Step* steps) const {
      map_detail::HugePageAllocator<Step>().deallocate(steps, count);
    }
  };
  std::vector<std::uint32_t, map_detail::HugePageAllocator<std::uint32_t>>
      label_;  ///< its own array: the
               ///< meeting scan streams
               ///< through it
  std::unique_ptr<Step[], StepsDeleter> step_;
  std::vector<std::uint32_t> queue_;  ///< the cells in the order the search took them
  std::vector<Meeting> meetings_;
};

}  // namespace skelgraph::detail
