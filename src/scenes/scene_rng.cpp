#include "scenes/scene_rng.hpp"

#include <limits>

namespace skelgraph::scenes_detail {

std::size_t SceneRng::index(std::size_t n) {
  const std::uint64_t range = n;
  // Largest multiple of range that fits: draws at or above it would favour small results.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  std::uint64_t draw = engine_();
  while (draw >= limit) draw = engine_();
  return std::size_t(draw % range);
}

}  // namespace skelgraph::scenes_detail
