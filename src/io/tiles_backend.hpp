#pragma once
// What a tiled build's result says of its backend: it makes no index of the whole map.

#include "skelgraph/map_backend.hpp"

#include <cstddef>

namespace skelgraph::io_detail {

/// Named "tiles", with no map: each tile's own index serves its build, its seams and the
/// final check. `points`: the map's.
inline DistanceBackend tilesBackend(std::size_t points) {
  DistanceBackend tiles;
  tiles.name = "tiles";
  tiles.reason = "each tile's own index, for its build, its seams and the final check";
  tiles.points_indexed = points;
  return tiles;
}

}  // namespace skelgraph::io_detail
