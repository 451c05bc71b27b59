<launch>
  <!-- Outdoors: the indoor odom-frame filter, plus the GPS through
       navsat_transform_node into a map-frame filter that publishes map -> odom. -->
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
  <arg name="gps_port" default="/dev/wheelchair/gps"/>
  <arg name="gps_fallback_port" default="/dev/ttyUSB1"/>
  <!-- The BU-353 speaks NMEA at 4800 baud; check_devices says when yours was set to another rate. -->
  <arg name="gps_baud" default="4800"/>
  <arg name="route" default="outdoor_quad"/>
  <arg name="seed" default="1"/>
  <!-- sim:=true only: fixed or randomized (sim/randomized_world.py: the seed draws the errors). -->
  <arg name="world" default="fixed"/>
  <arg name="rate" default="1.0"/>
  <!-- sim:=true only: false runs the simulation on the wall clock (no /clock; rate 1), as on the chair. -->
  <arg name="sim_clock" default="true"/>
  <arg name="imu_dropouts" default="false"/>
  <!-- sim:=true only: timed device faults, a file of config/faults/ by name or a path. -->
  <arg name="faults" default=""/>
  <!-- sim:=true only: topics whose subscribers must be connected before the route starts (by default what
       the filters and navsat read), and how long to wait. -->
  <arg name="sim_wait_for_topics" default="[/wheel/odom, /imu/data, /fix, /odometry/gps]"/>
  <arg name="sim_wait_timeout" default="60"/>
  <arg name="sim_port_dir" default="/tmp/wheelchair_sim"/>
  <arg name="calibration_file" default="$(find wheelchair_localization)/config/umbmark_calibration.yaml"/>
  <arg name="record" default=""/>
  <!-- In simulation, end the whole launch when the route is done (the experiments rely on it). -->
  <arg name="exit_when_done" default="true"/>
  <!-- The wheelchair model on; ekf_odom.yaml / ekf_map.yaml are the thesis' robot_localization configuration. -->
  <arg name="ekf_odom_config" default="$(find wheelchair_localization)/config/ekf_odom_chair.yaml"/>
  <arg name="ekf_map_config" default="$(find wheelchair_localization)/config/ekf_map_chair.yaml"/>

  <include file="$(find wheelchair_localization)/launch/include/chair_description.launch"/>
  <include file="$(find wheelchair_localization)/launch/include/devices.launch">
    <arg name="sim" value="$(arg sim)"/>
    <arg name="gps" value="true"/>
    <arg name="encoder_port" value="$(arg encoder_port)"/>
    <arg name="encoder_fallback_port" value="$(arg encoder_fallback_port)"/>
    <arg name="imu_port" value="$(arg imu_port)"/>
    <arg name="imu_fallback_port" value="$(arg imu_fallback_port)"/>
    <arg name="imu_rate_hz" value="$(arg imu_rate_hz)"/>
    <arg name="imu_baud" value="$(arg imu_baud)"/>
    <arg name="batch_delay_s" value="$(arg batch_delay_s)"/>
    <arg name="sim_step_s" value="$(arg sim_step_s)"/>
    <arg name="gps_port" value="$(arg gps_port)"/>
    <arg name="gps_fallback_port" value="$(arg gps_fallback_port)"/>
    <arg name="gps_baud" value="$(arg gps_baud)"/>
    <arg name="route" value="$(arg route)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="sim_clock" value="$(arg sim_clock)"/>
    <arg name="imu_dropouts" value="$(arg imu_dropouts)"/>
    <arg name="faults" value="$(arg faults)"/>
    <arg name="sim_port_dir" value="$(arg sim_port_dir)"/>
    <arg name="calibration_file" value="$(arg calibration_file)"/>
    <arg name="exit_when_done" value="$(arg exit_when_done)"/>
    <arg name="wait_for_topics"
         value="[/odometry/filtered, /odometry/filtered_map, /odometry/gps, /wheel/odom, /imu/data,
                 /ground_truth/odom, /fix]"
         if="$(eval record != '')"/>
    <arg name="wait_for_topics" value="$(arg sim_wait_for_topics)" unless="$(eval record != '')"/>
    <arg name="wait_timeout" value="$(arg sim_wait_timeout)"/>
  </include>
  <!-- The two filters and navsat in one process (filter_host: each sensor message read once for all three,
       their cycles in shared wake-ups, their outputs to each other inside the process); each reads its
       parameters from its own name's namespace, as a separate node would. one_process:=false starts them
       as three nodes, the layout of robot_localization's launch files. In one process ekf_map's services are
       under its name (ekf_map/set_pose...): roscpp serves a name once per process, and as separate nodes
       both filters claim /set_pose, the last one started winning. -->
  <arg name="one_process" default="true"/>
  <!-- How the filters and navsat run: network_thread (the default) or roscpp (a ros::Timer and a spinner,
       the usual roscpp node); docs/design/event_loop.md. -->
  <arg name="event_loop" default="network_thread"/>
  <group ns="ekf_odom" clear_params="true" if="$(arg one_process)">
    <rosparam command="load" file="$(arg ekf_odom_config)"/>
  </group>
  <group ns="ekf_map" clear_params="true" if="$(arg one_process)">
    <rosparam command="load" file="$(arg ekf_map_config)"/>
  </group>
  <group ns="navsat_transform" clear_params="true" if="$(arg one_process)">
    <rosparam command="load" file="$(find wheelchair_localization)/config/navsat_transform.yaml"/>
  </group>
  <node if="$(arg one_process)" pkg="wheelchair_localization" type="filter_host" name="localization"
        clear_params="true">
    <param name="event_loop" value="$(arg event_loop)"/>
    <rosparam param="nodes">
      - {type: ekf_node, name: ekf_odom}
      - {type: ekf_node, name: ekf_map,
         remap: ["odometry/filtered:=odometry/filtered_map", "gps/vel:=vel",
                 "set_pose:=ekf_map/set_pose", "toggle:=ekf_map/toggle", "enable:=ekf_map/enable"]}
      - {type: navsat_transform_node, name: navsat_transform,
         remap: ["gps/fix:=fix", "odometry/filtered:=odometry/filtered_map"]}
    </rosparam>
  </node>
  <group unless="$(arg one_process)">
    <node pkg="wheelchair_localization" type="ekf_node" name="ekf_odom" clear_params="true">
      <rosparam command="load" file="$(arg ekf_odom_config)"/>
      <param name="event_loop" value="$(arg event_loop)"/>
    </node>
    <node pkg="wheelchair_localization" type="ekf_node" name="ekf_map" clear_params="true">
      <rosparam command="load" file="$(arg ekf_map_config)"/>
      <param name="event_loop" value="$(arg event_loop)"/>
      <remap from="odometry/filtered" to="odometry/filtered_map"/>
      <remap from="gps/vel" to="vel"/>
    </node>
    <node pkg="wheelchair_localization" type="navsat_transform_node" name="navsat_transform" clear_params="true">
      <rosparam command="load" file="$(find wheelchair_localization)/config/navsat_transform.yaml"/>
      <param name="event_loop" value="$(arg event_loop)"/>
      <remap from="gps/fix" to="fix"/>
      <remap from="odometry/filtered" to="odometry/filtered_map"/>
    </node>
  </group>
  <include file="$(find wheelchair_localization)/launch/include/visualization.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="fixed_frame" value="map"/>
    <arg name="gps" value="true"/>
  </include>
  <node if="$(eval record != '')" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg record) /odometry/filtered /odometry/filtered_map /odometry/gps /wheel/odom /ground_truth/odom /fix /imu/data /diagnostics"/>
</launch>
