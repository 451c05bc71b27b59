<launch>
  <!-- The drivers, reading the chair's devices, or (sim:=true) the simulator's
       pseudo-terminals carrying the same bytes. -->
  <arg name="sim" default="false"/>
  <arg name="gps" default="false"/>
  <!-- The devices by their stable udev names (udev/, tools/install-udev-rules); where those rules are not
       installed the drivers fall back to the kernel's names below (and say so in the log). -->
  <arg name="encoder_port" default="/dev/wheelchair/encoders"/>
  <arg name="encoder_fallback_port" default="/dev/ttyACM0"/>
  <arg name="imu_port" default="/dev/wheelchair/imu"/>
  <arg name="imu_fallback_port" default="/dev/ttyUSB0"/>
  <arg name="gps_port" default="/dev/wheelchair/gps"/>
  <arg name="gps_fallback_port" default="/dev/ttyUSB1"/>
  <!-- The BU-353 speaks NMEA at 4800 baud; check_devices says when yours was set to another rate. -->
  <arg name="gps_baud" default="4800"/>
  <!-- The Orientus' output rate and the line that carries it (at most ~140 Hz at its factory 115200 baud;
       1 kHz needs 921600, on the device as on the driver). -->
  <arg name="imu_rate_hz" default="100"/>
  <arg name="imu_baud" default="115200"/>
  <!-- How long a sample may wait in its port for the next ones, read with them in one wake-up (s; 0: each
       at once). The drivers' default: under one filter cycle (30 Hz). -->
  <arg name="batch_delay_s" default="0.02"/>
  <!-- sim:=true only: the simulator's step (s); the Orientus emulator sends at most once a step, so a
       rate above 200 Hz needs a shorter one (1 kHz: 0.001). -->
  <arg name="sim_step_s" default="0.005"/>
  <arg name="sim_port_dir" default="/tmp/wheelchair_sim"/>
  <arg name="route" default="corridor_loop"/>
  <arg name="seed" default="1"/>
  <!-- sim:=true only: fixed (the error models' defaults) or randomized (the seed's own world). -->
  <arg name="world" default="fixed"/>
  <arg name="rate" default="1.0"/>
  <!-- sim:=true only: true runs on simulated time (/clock, at any rate); false on the wall clock in real
       time (rate 1), as the chair itself runs: no /clock into every node (bench/stack measures that way). -->
  <arg name="sim_clock" default="true"/>
  <arg name="imu_dropouts" default="false"/>
  <arg name="wait_for_topics" default="[]"/>
  <!-- How long (wall s) the simulator waits for the drivers and wait_for_topics before it starts anyway. -->
  <arg name="wait_timeout" default="60"/>
  <arg name="calibration_file" default=""/>
  <arg name="exit_when_done" default="true"/>
  <!-- Simulated faults: a file of config/faults/ by name, or a path (empty: none). -->
  <arg name="faults" default=""/>

  <arg name="encoder_device" value="$(arg sim_port_dir)/encoders" if="$(arg sim)"/>
  <arg name="encoder_device" value="$(arg encoder_port)" unless="$(arg sim)"/>
  <arg name="imu_device" value="$(arg sim_port_dir)/orientus" if="$(arg sim)"/>
  <arg name="imu_device" value="$(arg imu_port)" unless="$(arg sim)"/>
  <arg name="gps_device" value="$(arg sim_port_dir)/bu353" if="$(arg sim)"/>
  <arg name="gps_device" value="$(arg gps_port)" unless="$(arg sim)"/>

  <param name="/use_sim_time" value="$(eval sim and sim_clock)"/>

  <node if="$(arg sim)" pkg="wheelchair_localization" type="wheelchair_simulator" name="wheelchair_simulator"
        required="$(arg exit_when_done)" output="screen">
    <param name="route" value="$(arg route)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="world" value="$(arg world)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="with_gps" value="$(arg gps)"/>
    <param name="encoder_port" value="$(arg encoder_device)"/>
    <param name="imu_port" value="$(arg imu_device)"/>
    <param name="gps_port" value="$(arg gps_device)"/>
    <param name="imu_baud" value="$(arg imu_baud)"/>
    <param name="step_s" value="$(arg sim_step_s)"/>
    <param name="estimate_frame" value="map" if="$(arg gps)"/>
    <param name="faults" value="$(arg faults)"/>
    <rosparam param="wait_for_topics" subst_value="true">$(arg wait_for_topics)</rosparam>
    <param name="wait_timeout_s" value="$(arg wait_timeout)"/>
    <rosparam if="$(arg imu_dropouts)" param="imu_errors">{dropout_rate_per_s: 0.25}</rosparam>
  </node>

  <node pkg="wheelchair_localization" type="encoder_odometry" name="encoder_odometry" respawn="true">
    <param name="port" value="$(arg encoder_device)"/>
    <param name="fallback_port" value="$(arg encoder_fallback_port)" unless="$(arg sim)"/>
    <param name="fallback_port" value="" if="$(arg sim)"/>
    <param name="calibration_file" value="$(arg calibration_file)"/>
    <param name="batch_delay_s" value="$(arg batch_delay_s)"/>
  </node>
  <node pkg="wheelchair_localization" type="orientus_driver" name="orientus_driver" respawn="true">
    <param name="port" value="$(arg imu_device)"/>
    <param name="rate_hz" value="$(arg imu_rate_hz)"/>
    <param name="baud" value="$(arg imu_baud)"/>
    <param name="batch_delay_s" value="$(arg batch_delay_s)"/>
    <param name="fallback_port" value="$(arg imu_fallback_port)" unless="$(arg sim)"/>
    <param name="fallback_port" value="" if="$(arg sim)"/>
  </node>
  <node if="$(arg gps)" pkg="wheelchair_localization" type="nmea_gps_driver" name="nmea_gps_driver"
        respawn="true">
    <param name="port" value="$(arg gps_device)"/>
    <param name="fallback_port" value="$(arg gps_fallback_port)" unless="$(arg sim)"/>
    <param name="fallback_port" value="" if="$(arg sim)"/>
    <param name="baud" value="$(arg gps_baud)" unless="$(arg sim)"/>
    <param name="velocity_std_dev_mps" value="0.1"/>  <!-- the BU-353's specified velocity accuracy -->
  </node>
</launch>
