<launch>
  <!-- One simulated run, fused twice on the same sensor data: robot_localization's
       configuration (ns baseline) and the wheelchair model (ns chair). For
       bench/accuracy_live; no tf from the filters (they would fight over it). -->
  <arg name="route" default="corridor_loop"/>
  <arg name="seed" default="1"/>
  <!-- fixed (the error models' defaults) or randomized (sim/randomized_world.py: the seed draws the errors). -->
  <arg name="world" default="fixed"/>
  <arg name="rate" default="3"/>
  <arg name="gps" default="false"/>
  <arg name="record" default=""/>
  <arg name="sim_port_dir" default="/tmp/wheelchair_sim_bench"/>
  <arg name="imu_dropouts" default="false"/>
  <!-- The routes without GPS are the indoor ones: the chair gets its indoor compass floor there. -->
  <arg if="$(arg gps)" name="chair_odom_overlay" value=""/>
  <arg unless="$(arg gps)" name="chair_odom_overlay"
       value="$(find wheelchair_localization)/config/ekf_odom_chair_indoor.yaml"/>

  <include file="$(find wheelchair_localization)/launch/include/chair_description.launch"/>
  <include file="$(find wheelchair_localization)/launch/include/devices.launch">
    <arg name="sim" value="true"/>
    <arg name="gps" value="$(arg gps)"/>
    <arg name="route" value="$(arg route)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="imu_dropouts" value="$(arg imu_dropouts)"/>
    <arg name="sim_port_dir" value="$(arg sim_port_dir)"/>
    <arg name="calibration_file" value="$(find wheelchair_localization)/config/umbmark_calibration.yaml"/>
    <arg name="wait_for_topics" value="[/wheel/odom, /imu/data, /ground_truth/odom, /baseline/odometry/filtered]"/>
  </include>
  <include file="$(find wheelchair_localization)/launch/include/bench_filters.launch" ns="baseline">
    <arg name="gps" value="$(arg gps)"/>
    <arg name="odom_config" value="$(find wheelchair_localization)/config/ekf_odom.yaml"/>
    <arg name="map_config" value="$(find wheelchair_localization)/config/ekf_map.yaml"/>
  </include>
  <include file="$(find wheelchair_localization)/launch/include/bench_filters.launch" ns="chair">
    <arg name="gps" value="$(arg gps)"/>
    <arg name="odom_config" value="$(find wheelchair_localization)/config/ekf_odom_chair.yaml"/>
    <arg name="odom_overlay" value="$(arg chair_odom_overlay)"/>
    <arg name="map_config" value="$(find wheelchair_localization)/config/ekf_map_chair.yaml"/>
  </include>
  <node if="$(eval record != '')" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg record) /wheel/odom /ground_truth/odom /baseline/odometry/filtered /chair/odometry/filtered /baseline/odometry/filtered_map /chair/odometry/filtered_map /baseline/odometry/gps /chair/odometry/gps /diagnostics"/>
</launch>
