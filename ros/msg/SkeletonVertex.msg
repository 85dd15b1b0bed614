# One vertex of a skeleton graph: a node (the centre of a free-space polyhedron) or a gate
# (where two polyhedra meet).
uint8 NODE = 0
uint8 GATE = 1

uint8 kind                      # NODE or GATE
geometry_msgs/Point position    # m, in the graph's frame
float64 clearance               # m, distance to the nearest obstacle
