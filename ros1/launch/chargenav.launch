<!-- chargenav on a simulated robot (docs/ros.md): the simulator node and the navigation
     node for one scenario, on simulated time, optionally recording a bag.

     ROS_PACKAGE_PATH=build/ros1 roslaunch ros1/launch/chargenav.launch \
         scenario:=$PWD/data/scenarios/paper_moving.yaml params:=$PWD/ros1/params/paper_moving.yaml

     then send a goal (move_base action, or /move_base_simple/goal). -->
<launch>
  <arg name="scenario" doc="the scenario YAML the simulator runs (absolute path)"/>
  <arg name="params" doc="the navigation node's parameters (a YAML of declared option names)"/>
  <arg name="seed" default="-1" doc="the scenario's moving obstacles' seed (-1: the scenario's own)"/>
  <arg name="rate_factor" default="1.0" doc="simulated seconds per wall second"/>
  <arg name="realism" default="realistic" doc="the lidar's level: ideal, realistic, harsh"/>
  <arg name="publish_map_odom" default="true" doc="the simulator publishes map -> odom (a localisation)"/>
  <arg name="sim_map" default="true" doc="the simulator publishes the known map on /map (a map server)"/>
  <arg name="map" default="" doc="a map file the navigation node loads and publishes itself (~map)"/>
  <arg name="bag" default="" doc="record an episode into this bag file (empty: no recording)"/>

  <param name="use_sim_time" value="true"/>

  <node pkg="chargenav_ros1" type="chargenav_ros1_sim" name="chargenav_sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <param name="realism" value="$(arg realism)"/>
    <param name="publish_map_odom" value="$(arg publish_map_odom)"/>
    <param name="publish_map" value="$(arg sim_map)"/>
  </node>

  <node pkg="chargenav_ros1" type="chargenav_ros1_node" name="chargenav" output="screen" required="true">
    <rosparam command="load" file="$(arg params)"/>
    <param name="map" value="$(arg map)"/>
  </node>

  <node if="$(eval bag != '')" pkg="rosbag" type="record" name="chargenav_record"
        args="-O $(arg bag) /map /odom /scan /cmd_vel /plan /ground_truth/odom /move_base/goal /move_base/result /move_base_simple/goal /chargenav/status /chargenav/cmd_cause"/>
</launch>
