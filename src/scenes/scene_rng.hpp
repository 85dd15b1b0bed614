#pragma once
// The scenes' random numbers: std::mt19937_64's raw output, which the C++ standard fixes bit
// for bit, turned into doubles and indices by our own arithmetic. std::uniform_*_distribution
// is not used because its output differs between standard libraries.

#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace skelgraph::scenes_detail {

class SceneRng {
 public:
  explicit SceneRng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), from the top 53 bits of one draw.
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Uniform integer in [0, n), n > 0, without modulo bias (rejection of the top remainder).
  std::size_t index(std::size_t n);

  /// True with probability p.
  bool chance(double p) { return uniform() < p; }

 private:
  std::mt19937_64 engine_;
};

/// Fisher-Yates shuffle with SceneRng (std::shuffle's draws are library-specific too).
template <class T>
void shuffle(std::vector<T>& items, SceneRng& rng) {
  for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[rng.index(i)]);
}

}  // namespace skelgraph::scenes_detail
