#pragma once
// The part of a grid's free space that a map encloses: the inside of a scanned tunnel,
// cave or building, as opposed to the empty space around an open scan (beyond its open ends
// and the gaps in its walls), which is free in the map but is not space the scan describes.

#include "map/occupancy_grid.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace skelgraph::map_detail {

/// Number of lattice directions the enclosure test casts along: the 6 axes, 12 edge and
/// 8 corner diagonals.
constexpr int kEnclosureDirections = 26;

/// The least number of the 26 directions that must be blocked for a fraction `fraction`
/// of them (rounded up; 0 for a fraction of 0).
int enclosureHitsFor(double fraction);

/// Which faces of the grid block a direction that leaves through them: the bounds' top is
/// the skeleton's ceiling plane, its bottom a floor plane where artificial_floor is on. A
/// grid over a map with those planes has them as occupied cells already; one over the bare
/// map (the evaluation's) needs them said here. The bottom blocks where the bounds cut the
/// map in z; `sides` mark where they cut its sides (a crop: the scan goes on beyond), which
/// enclosedCellsPastCuts looks past and enclosedCells would take as blocking.
struct EnclosureFaces {
  bool top = true;
  bool bottom = false;
  std::array<bool, 4> sides{};  ///< x min, x max, y min, y max

  /// The sides that cut into `map_extent` (by more than `tolerance`): those of `bounds`
  /// lying inside it.
  static std::array<bool, 4> cutSides(const Aabb& bounds, const Aabb& map_extent, double tolerance);
  /// The faces as the skeleton's build takes them: the top (its ceiling plane), the bottom
  /// with an artificial floor, and the sides and the bottom of `bounds` that crop
  /// `map_extent` by more than `tolerance` (none where the extent is not known).
  static EnclosureFaces ofBuild(const Aabb& bounds, bool artificial_floor,
                                const std::optional<Aabb>& map_extent, double tolerance);
};

/// Of the 8 horizontal directions (the axes and diagonals of x and y), the least number that
/// must be blocked too: the ceiling plane above and the ground below alone block 18 of the
/// 26, so open ground beside a scan would pass on one stray hit. A tunnel's sides block 6,
/// a room's walls all 8.
constexpr int kMinHorizontalHits = 4;

/// The free cells of `grid` from which at least `min_hits` of the 26 lattice directions, and
/// kMinHorizontalHits of the horizontal ones, run into a cell that is not free before they
/// leave the grid (or leave it through a blocking face), as bits in freeBits()' layout (bit c % 64
/// of word c / 64). Inside a tunnel only the directions along its axis run out; beside an open scan
/// half of them or more leave through the sides and the open top or bottom. The distance along a
/// direction does not matter: a hall is enclosed by walls far away. Linear in the cells
/// (bit-parallel, 64 cells a word); deterministic.
std::vector<std::uint64_t> enclosedCells(const OccupancyGrid& grid, int min_hits,
                                         EnclosureFaces faces = {});

/// How far past a side of the bounds that crops the map the enclosure of a crop looks, in
/// the skeleton's max_ray_length: one ray length leaves pieces of a tunnel cropped across its
/// drift unreached, two or more give the graph of the map's whole extent (docs/algorithm.md).
inline constexpr double kCropEnclosureRays = 4;

/// The box a crop's enclosure is decided on: `bounds` grown past each side that cuts into
/// `map_extent` by `reach` (within the extent, and within `answered`, the box where the
/// distances describe the map: DistanceMap::region); its top is the map's (plus
/// `tolerance`) where the bounds rise above that by more than `tolerance`. Above the scan
/// lies nothing it saw: a lattice walk rising through a gap in a cave's roof would run on
/// through the empty layer up to the bounds' top and, on a diagonal, out through a side,
/// and bounds a few metres taller than the scan would leave the cave's inside in pieces.
Aabb pastCuts(const Aabb& bounds, const Aabb& map_extent, const EnclosureFaces& faces, double reach,
              double tolerance, const std::optional<Aabb>& answered = std::nullopt);

/// enclosedCells for a grid whose bounds crop the sides of the map (`faces.sides`), or rise
/// above it: the scan goes on beyond a cut side, so the enclosure is decided as if the bounds
/// reached `beyond` there (pastCuts): on a grid of the same cells grown past each cut side to
/// `beyond` and ending at its top (a blocking face), whose sides are open (as a tile's are),
/// and read back at `grid`'s free cells (none enclosed above that top, for min_hits > 0).
/// A cut side that blocked would close in the empty space around an open scan (a tunnel's rock,
/// free in the map) wherever the bounds cut the tunnel. `obstacles` is what `grid` was computed
/// from; the grown grid is held to `max_cells` and `memory_limit_bytes` and throws as
/// OccupancyGrid does. Without a cut side or a lower top, enclosedCells(grid, min_hits, faces).
std::vector<std::uint64_t> enclosedCellsPastCuts(const DistanceMap& obstacles,
                                                 const OccupancyGrid& grid, int min_hits,
                                                 EnclosureFaces faces, const Aabb& beyond,
                                                 std::size_t max_cells,
                                                 std::size_t memory_limit_bytes);

/// The enclosed cells of a build's grid, over its bounds (grid.bounds()), by the rule the
/// build and the evaluation share: with the map's extent known, enclosedCellsPastCuts up to
/// pastCuts(bounds, map_extent, faces, reach, grid.margin(), obstacles.region()); without,
/// enclosedCells. The faces are EnclosureFaces::ofBuild's (the bottom blocks with
/// `artificial_floor`). Throws as enclosedCellsPastCuts does.
std::vector<std::uint64_t> enclosedCellsOfBuild(const DistanceMap& obstacles,
                                                const OccupancyGrid& grid, int min_hits,
                                                bool artificial_floor,
                                                const std::optional<Aabb>& map_extent, double reach,
                                                std::size_t max_cells,
                                                std::size_t memory_limit_bytes);

/// Whether bit `cell` is set in bits of freeBits()' layout.
inline bool testCellBit(const std::vector<std::uint64_t>& bits, std::size_t cell) {
  return ((bits[cell >> 6] >> (cell & 63)) & 1u) != 0;
}

/// Whether the cell of `grid` holding p has its bit set in `bits` (false outside the grid).
inline bool testPointBit(const OccupancyGrid& grid, const std::vector<std::uint64_t>& bits,
                         const Vec3& p) {
  const auto cell = grid.cellOf(p);
  return cell && testCellBit(bits, *cell);
}

/// Whether the cell of `grid` holding p, or one of its 26 neighbours, has its bit set in
/// `bits`: a point beside the enclosed space (a gate in a doorway, a vertex one cell from a
/// wall, where the cell's own centre is not free) counts as in it.
bool nearPointBit(const OccupancyGrid& grid, const std::vector<std::uint64_t>& bits, const Vec3& p);

/// Whether every point of the segment a-b, at steps of half a cell, passes nearPointBit.
bool segmentNearBits(const OccupancyGrid& grid, const std::vector<std::uint64_t>& bits,
                     const Vec3& a, const Vec3& b);

}  // namespace skelgraph::map_detail
