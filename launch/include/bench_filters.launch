<launch>
  <!-- An odom-frame filter and (gps:=true) navsat_transform_node + a map-frame
       filter, reading the drivers' global topics, publishing in this namespace. -->
  <arg name="gps" default="false"/>
  <arg name="odom_config"/>
  <arg name="map_config"/>
  <!-- Loaded after odom_config when given (indoors: config/ekf_odom_chair_indoor.yaml). -->
  <arg name="odom_overlay" default=""/>
  <node pkg="wheelchair_localization" type="ekf_node" name="ekf_odom" clear_params="true">
    <rosparam command="load" file="$(arg odom_config)"/>
    <rosparam if="$(eval odom_overlay != '')" command="load" file="$(arg odom_overlay)"/>
    <param name="publish_tf" value="false"/>
    <remap from="wheel/odom" to="/wheel/odom"/>
    <remap from="imu/data" to="/imu/data"/>
  </node>
  <group if="$(arg gps)">
    <node pkg="wheelchair_localization" type="ekf_node" name="ekf_map" clear_params="true">
      <rosparam command="load" file="$(arg map_config)"/>
      <param name="publish_tf" value="false"/>
      <remap from="wheel/odom" to="/wheel/odom"/>
      <remap from="imu/data" to="/imu/data"/>
      <remap from="odometry/filtered" to="odometry/filtered_map"/>
      <remap from="gps/vel" to="/vel"/>
    </node>
    <node pkg="wheelchair_localization" type="navsat_transform_node" name="navsat_transform" clear_params="true">
      <rosparam command="load" file="$(find wheelchair_localization)/config/navsat_transform.yaml"/>
      <remap from="gps/fix" to="/fix"/>
      <remap from="imu/data" to="/imu/data"/>
      <remap from="odometry/filtered" to="odometry/filtered_map"/>
    </node>
  </group>
</launch>
