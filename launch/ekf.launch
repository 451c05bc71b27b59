<launch>
  <!-- ekf_node with a robot_localization-format parameter file:
       roslaunch wheelchair_localization ekf.launch config:=/path/to/ekf.yaml -->
  <arg name="config" default="$(find wheelchair_localization)/config/jackal_regression.yaml"/>
  <arg name="node_name" default="ekf_node"/>
  <node pkg="wheelchair_localization" type="ekf_node" name="$(arg node_name)" clear_params="true" output="screen">
    <rosparam command="load" file="$(arg config)"/>
  </node>
</launch>
