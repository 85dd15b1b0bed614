<!-- The skelgraph node with RViz showing the map, the graph and the last planned path.
     Example: roslaunch skelgraph skelgraph.launch map_file:=$PWD/office.pcd preset:=machine_hall -->
<launch>
  <arg name="map_file" default="" doc="map file to build at start-up (absolute path)"/>
  <arg name="map_topic" default="map"/>
  <arg name="preset" default=""/>
  <arg name="frame_id" default="map"/>
  <arg name="threads" default="1"/>
  <arg name="clearance_weight" default="0.0"/>
  <arg name="rviz" default="true" doc="start RViz"/>

  <include file="$(find skelgraph)/launch/skelgraph_headless.launch">
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="map_topic" value="$(arg map_topic)"/>
    <arg name="preset" value="$(arg preset)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="threads" value="$(arg threads)"/>
    <arg name="clearance_weight" value="$(arg clearance_weight)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find skelgraph)/rviz/skelgraph.rviz -f $(arg frame_id)"/>
</launch>
