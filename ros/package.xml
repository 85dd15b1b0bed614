<?xml version="1.0"?>
<package format="2">
  <name>skelgraph</name>
  <version>0.1.0</version>
  <description>
    Sparse skeleton graphs of the free space of 3D maps, and path planning on them: a node
    that builds the graph from a map file or a PointCloud2 topic, publishes it with markers,
    and answers nav_msgs/GetPlan requests.
  </description>
  <maintainer email="maintainers@users.noreply.skelgraph.example">skelgraph maintainers</maintainer>
  <!-- The project has not chosen a license yet. -->
  <license>unspecified</license>

  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rviz</exec_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
