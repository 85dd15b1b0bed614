# An undirected edge between two vertices (indices into SkeletonGraph.vertices), listed once
# with source < target.
uint32 source
uint32 target
float64 length    # m, Euclidean
