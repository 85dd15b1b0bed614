<!-- The skelgraph node alone (robots, tests). roslaunch starts nodes in ~/.ros, so give
     map_file as an absolute path. Any other private parameter (a skeleton parameter by its
     name, bounds, start, memory_limit_mb, save_path) can be added with <param> in a launch
     file that includes this one, or set with rosparam before the node starts. -->
<launch>
  <arg name="map_file" default="" doc="map file to build at start-up (absolute path), any format the CLI reads"/>
  <arg name="map_topic" default="map" doc="sensor_msgs/PointCloud2 maps to build"/>
  <arg name="preset" default="" doc="parameter preset (empty: the maze defaults)"/>
  <arg name="frame_id" default="map" doc="frame of the map file"/>
  <arg name="threads" default="1" doc="threads for the build's rays"/>
  <arg name="clearance_weight" default="0.0" doc="planner: favour wide passages (0: shortest)"/>

  <node pkg="skelgraph" type="skelgraph_node" name="skelgraph" output="screen" required="true">
    <param name="map_file" value="$(arg map_file)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <param name="preset" value="$(arg preset)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="clearance_weight" value="$(arg clearance_weight)"/>
  </node>
</launch>
