<launch>
  <!-- Indoors: wheel encoders + Orientus fused by ekf_node in the odom frame, as
       the original experiment did. sim:=true runs the simulator instead of the
       chair's devices (the drivers still read bytes from ports). -->
  <arg name="sim" default="false"/>
  <arg name="rviz" default="false"/>
  <!-- The devices by their stable udev names (udev/, tools/install-udev-rules); where those rules are not
       installed the drivers fall back to the kernel's names below (and say so in the log). -->
  <arg name="encoder_port" default="/dev/wheelchair/encoders"/>
  <arg name="encoder_fallback_port" default="/dev/ttyACM0"/>
  <arg name="imu_port" default="/dev/wheelchair/imu"/>
  <arg name="imu_fallback_port" default="/dev/ttyUSB0"/>
  <!-- The Orientus' output rate and the baud rate that carries it (1 kHz: 921600). -->
  <arg name="imu_rate_hz" default="100"/>
  <arg name="imu_baud" default="115200"/>
  <!-- How long a sample may wait in its port for the next ones, read with them (s; 0: each at once). -->
  <arg name="batch_delay_s" default="0.02"/>
  <!-- sim:=true only: the simulator's step (an IMU rate above 200 Hz needs 1 / rate). -->
  <arg name="sim_step_s" default="0.005"/>
  <arg name="route" default="corridor_loop"/>
  <arg name="seed" default="1"/>
  <!-- sim:=true only: fixed or randomized (sim/randomized_world.py: the seed draws the errors). -->
  <arg name="world" default="fixed"/>
  <arg name="rate" default="1.0"/>
  <!-- sim:=true only: false runs the simulation on the wall clock (no /clock; rate 1), as on the chair. -->
  <arg name="sim_clock" default="true"/>
  <arg name="sim_port_dir" default="/tmp/wheelchair_sim"/>
  <!-- sim:=true only: timed device faults, a file of config/faults/ by name or a path. -->
  <arg name="faults" default=""/>
  <arg name="calibration_file" default="$(find wheelchair_localization)/config/umbmark_calibration.yaml"/>
  <arg name="record" default=""/>
  <!-- In simulation, end the whole launch when the route is done (the experiments rely on it). -->
  <arg name="exit_when_done" default="true"/>
  <!-- The wheelchair model on; config/ekf_odom.yaml is the thesis' robot_localization configuration. -->
  <arg name="ekf_config" default="$(find wheelchair_localization)/config/ekf_odom_chair.yaml"/>
  <!-- Indoor settings of the wheelchair model, loaded after ekf_config ("" for none). -->
  <arg name="ekf_overlay" default="$(find wheelchair_localization)/config/ekf_odom_chair_indoor.yaml"/>

  <include file="$(find wheelchair_localization)/launch/include/chair_description.launch"/>
  <include file="$(find wheelchair_localization)/launch/include/devices.launch">
    <arg name="sim" value="$(arg sim)"/>
    <arg name="encoder_port" value="$(arg encoder_port)"/>
    <arg name="encoder_fallback_port" value="$(arg encoder_fallback_port)"/>
    <arg name="imu_port" value="$(arg imu_port)"/>
    <arg name="imu_fallback_port" value="$(arg imu_fallback_port)"/>
    <arg name="imu_rate_hz" value="$(arg imu_rate_hz)"/>
    <arg name="imu_baud" value="$(arg imu_baud)"/>
    <arg name="batch_delay_s" value="$(arg batch_delay_s)"/>
    <arg name="sim_step_s" value="$(arg sim_step_s)"/>
    <arg name="route" value="$(arg route)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="sim_clock" value="$(arg sim_clock)"/>
    <arg name="sim_port_dir" value="$(arg sim_port_dir)"/>
    <arg name="faults" value="$(arg faults)"/>
    <arg name="calibration_file" value="$(arg calibration_file)"/>
    <arg name="exit_when_done" value="$(arg exit_when_done)"/>
    <!-- The route starts once the filter (and a recorder) is connected to what it reads. -->
    <arg name="wait_for_topics" value="[/odometry/filtered, /wheel/odom, /imu/data, /ground_truth/odom]"
         if="$(eval record != '')"/>
    <arg name="wait_for_topics" value="[/wheel/odom, /imu/data]" unless="$(eval record != '')"/>
  </include>
  <!-- How the filter runs: network_thread (the default) or roscpp (a ros::Timer and a spinner, the usual
       roscpp node); docs/design/event_loop.md. -->
  <arg name="event_loop" default="network_thread"/>
  <node pkg="wheelchair_localization" type="ekf_node" name="ekf_odom" clear_params="true">
    <rosparam command="load" file="$(arg ekf_config)"/>
    <rosparam if="$(eval ekf_overlay != '')" command="load" file="$(arg ekf_overlay)"/>
    <param name="event_loop" value="$(arg event_loop)"/>
  </node>
  <include file="$(find wheelchair_localization)/launch/include/visualization.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="fixed_frame" value="odom"/>
  </include>
  <node if="$(eval record != '')" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg record) /odometry/filtered /wheel/odom /ground_truth/odom /imu/data /diagnostics /sim/fault_events"/>
</launch>
