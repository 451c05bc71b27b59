<launch>
  <!-- The chair's sensor frames (urdf/c300.urdf) as static transforms base_link -> {imu_link, gps_link, ...}. -->
  <param name="robot_description" textfile="$(find wheelchair_localization)/urdf/c300.urdf"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
</launch>
