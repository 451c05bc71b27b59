<?xml version="1.0"?>
<!-- The Permobil C300's sensor frames: the one place they are defined. The
     simulator reads the GPS antenna offset from here too. base_link is midway
     between the drive wheels on the ground, x forward, z up (REP-103). -->
<robot name="permobil_c300">
  <link name="base_link"/>
  <link name="imu_link"/>
  <link name="gps_link"/>
  <link name="left_encoder_link"/>
  <link name="right_encoder_link"/>
  <!-- Orientus under the seat, axes aligned with the chair (FLU in ROS; the driver converts from FRD). -->
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0.10 0.0 0.45" rpy="0 0 0"/>
  </joint>
  <!-- BU-353 puck on a mast behind the backrest. -->
  <joint name="gps_joint" type="fixed">
    <parent link="base_link"/>
    <child link="gps_link"/>
    <origin xyz="-0.25 0.0 1.10" rpy="0 0 0"/>
  </joint>
  <!-- Skate wheels against the drive tyres: wheelbase 0.56 m. -->
  <joint name="left_encoder_joint" type="fixed">
    <parent link="base_link"/>
    <child link="left_encoder_link"/>
    <origin xyz="0.0 0.28 0.17" rpy="0 0 0"/>
  </joint>
  <joint name="right_encoder_joint" type="fixed">
    <parent link="base_link"/>
    <child link="right_encoder_link"/>
    <origin xyz="0.0 -0.28 0.17" rpy="0 0 0"/>
  </joint>
</robot>
