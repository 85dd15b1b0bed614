# A sparse skeleton graph of a map's free space.
std_msgs/Header header          # stamp: when the build finished; frame_id: the map's frame
SkeletonVertex[] vertices
SkeletonEdge[] edges
BuildStats stats
