# How a skeleton graph was built.
string map                      # the map file, or the topic the cloud came from
string preset                   # the parameter preset ("" when the maze defaults were used)
string backend                  # distance backend ("kdtree" or "grid")
uint32 map_points               # obstacle points the graph was built on
uint32 nodes
uint32 gates
uint32 edges
uint32 components               # connected components of the graph
bool complete                   # false when a limit (max_nodes, time_limit_s) stopped the build
geometry_msgs/Point bounds_min  # m, the box the skeleton fills
geometry_msgs/Point bounds_max
geometry_msgs/Point start       # m, where the growth started
float64 load_time_s             # reading and setting up the map
float64 build_time_s            # the whole build, load included
