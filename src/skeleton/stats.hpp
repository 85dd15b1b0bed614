#pragma once
// Named counters of what the build did (rejections, repairs, loops), reported in the
// graph's meta.stats so users can see why a skeleton looks the way it does.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace skelgraph::detail {

struct BuildStats {
  std::size_t frontiers_created = 0;
  std::size_t frontiers_blind = 0;
  std::size_t frontiers_invalid = 0;
  std::size_t frontiers_fallback_used = 0;
  std::size_t frontiers_open_direction_used = 0;  ///< our extra fallback (white-ray mean)
  std::size_t frontiers_consumed_by_loops = 0;
  std::size_t nodes_rejected_bounds = 0;
  std::size_t nodes_rejected_outside = 0;  ///< outside the enclosed space (inside_fraction)
  std::size_t nodes_rejected_floor = 0;
  std::size_t nodes_rejected_few_black = 0;
  std::size_t nodes_rejected_small = 0;
  std::size_t nodes_rejected_absorbed = 0;
  std::size_t nodes_rejected_hull = 0;
  std::size_t nodes_rejected_unconnectable = 0;
  std::size_t centres_kept_at_origin = 0;  ///< rectified centre not clear: node stays put
  std::size_t gates_moved = 0;             ///< gate moved off the frontier to a clear point
  std::size_t intermediate_vertices = 0;   ///< vertices added to route around an obstacle
  std::size_t loops_formed = 0;
  std::size_t loops_refused_redundant = 0;
  std::size_t loops_refused_blocked = 0;
  std::size_t edges_removed_final_check = 0;
  std::size_t reseeds_tried = 0;       ///< uncovered lattice points expanded as new roots
  std::size_t reseeds_grown = 0;       ///< of which became nodes
  std::size_t bridges_added = 0;       ///< segments joining a re-seeded piece to the graph
  std::size_t grid_bridges_added = 0;  ///< of which along grid paths (no one segment could)
  std::size_t grid_cycles_added =
      0;  ///< grid paths closing cycles no segment closes (loop_stretch)
  std::size_t isolated_vertices_dropped = 0;  ///< vertices left without any connection
  std::size_t nodes_removed = 0;  ///< online: nodes whose polyhedron or vertex new points blocked

  std::vector<std::pair<std::string, double>> named() const {
    return {{"frontiers_created", double(frontiers_created)},
            {"frontiers_blind", double(frontiers_blind)},
            {"frontiers_invalid", double(frontiers_invalid)},
            {"frontiers_fallback_used", double(frontiers_fallback_used)},
            {"frontiers_open_direction_used", double(frontiers_open_direction_used)},
            {"frontiers_consumed_by_loops", double(frontiers_consumed_by_loops)},
            {"nodes_rejected_bounds", double(nodes_rejected_bounds)},
            {"nodes_rejected_outside", double(nodes_rejected_outside)},
            {"nodes_rejected_floor", double(nodes_rejected_floor)},
            {"nodes_rejected_few_black", double(nodes_rejected_few_black)},
            {"nodes_rejected_small", double(nodes_rejected_small)},
            {"nodes_rejected_absorbed", double(nodes_rejected_absorbed)},
            {"nodes_rejected_hull", double(nodes_rejected_hull)},
            {"nodes_rejected_unconnectable", double(nodes_rejected_unconnectable)},
            {"centres_kept_at_origin", double(centres_kept_at_origin)},
            {"gates_moved", double(gates_moved)},
            {"intermediate_vertices", double(intermediate_vertices)},
            {"loops_formed", double(loops_formed)},
            {"loops_refused_redundant", double(loops_refused_redundant)},
            {"loops_refused_blocked", double(loops_refused_blocked)},
            {"edges_removed_final_check", double(edges_removed_final_check)},
            {"reseeds_tried", double(reseeds_tried)},
            {"reseeds_grown", double(reseeds_grown)},
            {"bridges_added", double(bridges_added)},
            {"grid_bridges_added", double(grid_bridges_added)},
            {"grid_cycles_added", double(grid_cycles_added)},
            {"isolated_vertices_dropped", double(isolated_vertices_dropped)},
            {"nodes_removed", double(nodes_removed)}};
  }
};

}  // namespace skelgraph::detail
