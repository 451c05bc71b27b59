<launch>
  <!-- Paths for rviz (and for anyone watching): filtered, wheel odometry, GPS, ground truth. -->
  <arg name="rviz" default="false"/>
  <arg name="fixed_frame" default="odom"/>
  <arg name="gps" default="false"/>
  <node pkg="wheelchair_localization" type="trajectory_paths" name="trajectory_paths">
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <rosparam param="odometry_topics" subst_value="true">
      - odometry/filtered
      - wheel/odom
      - ground_truth/odom
    </rosparam>
    <rosparam if="$(arg gps)" param="odometry_topics">
      - odometry/filtered
      - odometry/filtered_map
      - wheel/odom
      - ground_truth/odom
      - odometry/gps
    </rosparam>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" required="false"
        args="-d $(find wheelchair_localization)/config/trajectory.rviz -f $(arg fixed_frame)"/>
</launch>
