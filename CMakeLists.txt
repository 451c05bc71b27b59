cmake_minimum_required(VERSION 3.10)
project(wheelchair_localization)

if(NOT CMAKE_BUILD_TYPE)
  # Benchmarks are compared against Release builds of other packages.
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  message_generation
  nav_msgs
  rosbag
  roscpp
  rosgraph_msgs
  rospy
  sensor_msgs
  std_srvs
  tf2
  tf2_eigen
  tf2_geometry_msgs
  tf2_msgs
  tf2_ros
  topic_tools
)
find_package(Eigen3 REQUIRED)
# Debian's libgeographiclib-dev ships its find module outside CMake's default path.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_python_setup()

add_service_files(FILES FromLL.srv SetDatum.srv SetPose.srv ToLL.srv ToggleFilterProcessing.srv)
generate_messages(DEPENDENCIES geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_filter ${PROJECT_NAME}_chair ${PROJECT_NAME}_navsat ${PROJECT_NAME}_conversion
            ${PROJECT_NAME}_loop
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs message_runtime nav_msgs rosbag roscpp rosgraph_msgs rospy
                 sensor_msgs std_srvs tf2 tf2_eigen tf2_geometry_msgs tf2_msgs tf2_ros topic_tools
  DEPENDS EIGEN3 GeographicLib
)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${GeographicLib_INCLUDE_DIRS}
                    ${YAML_CPP_INCLUDE_DIR})

# ROS-free filter core: Eigen only, no ROS headers.
add_library(${PROJECT_NAME}_filter
  src/filter/bias_states.cpp
  src/filter/covariance_guard.cpp
  src/filter/ekf.cpp
  src/filter/fusion_scheduler.cpp
  src/filter/measurement.cpp
  src/filter/measurement_jacobian.cpp
  src/filter/measurement_update.cpp
  src/filter/motion_model.cpp
  src/filter/process_noise.cpp
)

# The wheelchair model: one measurement model per kind of sensor input (ROS-free too).
add_library(${PROJECT_NAME}_chair
  src/chair/biased_sensor_models.cpp
  src/chair/chair_model.cpp
  src/chair/chair_model_bias_states.cpp
  src/chair/chair_model_late_data.cpp
  src/chair/compass_model.cpp
  src/chair/doppler_noise_estimator.cpp
  src/chair/gps_error_process_estimator.cpp
  src/chair/gps_fix_model.cpp
  src/chair/ground_speed_model.cpp
  src/chair/magnetic_field_check.cpp
  src/chair/measurement_rows.cpp
  src/chair/multipath_step_detector.cpp
  src/chair/steady_driving_detector.cpp
  src/chair/still_gyro_average.cpp
  src/chair/wheel_odometry_model.cpp
  src/chair/yaw_consistency_gate.cpp
  src/chair/zero_velocity_detector.cpp
)
target_link_libraries(${PROJECT_NAME}_chair ${PROJECT_NAME}_filter)

# ROS-free: sensor readings (Eigen types in known frames) into filter measurements (REP-103/145 frames).
add_library(${PROJECT_NAME}_conversion src/conversion/measurement_conversion.cpp src/conversion/sensor_readings.cpp)
target_link_libraries(${PROJECT_NAME}_conversion ${PROJECT_NAME}_filter)

# ROS-free: how long the event loop sleeps between filter cycles.
add_library(${PROJECT_NAME}_loop src/loop/cycle_sleep_policy.cpp)

# ROS wrapper pieces shared by the node and its tests.
add_library(${PROJECT_NAME}_ros
  src/ros/chair_model_parameters.cpp
  src/ros/cycle_loop.cpp
  src/ros/ekf_diagnostics.cpp
  src/ros/ekf_engine.cpp
  src/ros/ekf_node.cpp
  src/ros/ekf_parameters.cpp
  src/ros/filter_host_parameters.cpp
  src/ros/filter_output.cpp
  src/ros/network_thread_clock.cpp
  src/ros/network_thread_cycles.cpp
  src/ros/parameter_reading.cpp
  src/ros/parameter_source.cpp
  src/ros/roscpp_timer_cycles.cpp
  src/ros/sensor_subscriber.cpp
  src/ros/transform_lookup.cpp
  src/ros/yaml_parameters.cpp
)
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_chair ${PROJECT_NAME}_conversion ${PROJECT_NAME}_loop
                      ${PROJECT_NAME}_filter ${catkin_LIBRARIES}
                      ${YAML_CPP_LIBRARIES})

add_executable(ekf_node src/nodes/ekf_node.cpp)
target_link_libraries(ekf_node ${PROJECT_NAME}_ros)

# ROS-free geodesy: GeographicLib only.
add_library(${PROJECT_NAME}_navsat src/navsat/geodetic_conversions.cpp src/navsat/navsat_transform.cpp)
target_link_libraries(${PROJECT_NAME}_navsat ${GeographicLib_LIBRARIES})

add_library(${PROJECT_NAME}_navsat_ros src/ros/navsat_engine.cpp src/ros/navsat_parameters.cpp
            src/ros/navsat_transform_node.cpp)
add_dependencies(${PROJECT_NAME}_navsat_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_navsat_ros ${PROJECT_NAME}_navsat ${PROJECT_NAME}_ros)
add_executable(navsat_transform_node src/nodes/navsat_transform_node.cpp)
add_dependencies(navsat_transform_node ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
target_link_libraries(navsat_transform_node ${PROJECT_NAME}_navsat_ros)
# ekf_node and navsat_transform_node instances in one process (filter_host.h).
add_executable(filter_host src/nodes/filter_host.cpp src/ros/filter_host.cpp)
target_link_libraries(filter_host ${PROJECT_NAME}_navsat_ros)
add_library(${PROJECT_NAME}_offline src/ros/offline_runner.cpp src/ros/bag_writer.cpp)
target_link_libraries(${PROJECT_NAME}_offline ${PROJECT_NAME}_navsat_ros)
add_executable(ekf_offline src/nodes/ekf_offline.cpp)
target_link_libraries(ekf_offline ${PROJECT_NAME}_offline)

install(TARGETS ekf_node ekf_offline navsat_transform_node filter_host ${PROJECT_NAME}_filter ${PROJECT_NAME}_chair ${PROJECT_NAME}_ros ${PROJECT_NAME}_navsat
  ${PROJECT_NAME}_navsat_ros ${PROJECT_NAME}_offline ${PROJECT_NAME}_conversion ${PROJECT_NAME}_loop
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch udev urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/replay_bag scripts/encoder_odometry scripts/orientus_driver
  scripts/nmea_gps_driver scripts/wheelchair_simulator scripts/trajectory_paths scripts/run_experiments
  scripts/umbmark scripts/magcal scripts/loop_report scripts/check_devices
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Benchmarks: built by `make bench`, not by default.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(ekf_core_bench EXCLUDE_FROM_ALL bench/ekf_core_bench.cpp)
  target_link_libraries(ekf_core_bench ${PROJECT_NAME}_filter benchmark::benchmark)
endif()
add_executable(roscpp_floor_node EXCLUDE_FROM_ALL bench/roscpp_floor_node.cpp)
target_link_libraries(roscpp_floor_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_filter_core
    test/gtest/test_motion_model.cpp
    test/gtest/test_measurement_update.cpp
    test/gtest/test_ekf.cpp
    test/gtest/test_ekf_bias_states.cpp
    test/gtest/test_fusion_scheduler.cpp
  )
  target_link_libraries(test_filter_core ${PROJECT_NAME}_filter gtest_main)
  catkin_add_gtest(test_measurement_conversion test/gtest/test_measurement_conversion.cpp
                   test/gtest/test_sensor_readings.cpp)
  target_link_libraries(test_measurement_conversion ${PROJECT_NAME}_conversion gtest_main)
  catkin_add_gtest(test_parameter_source test/gtest/test_parameter_source.cpp
                   test/gtest/test_chair_model_parameters.cpp)
  target_link_libraries(test_parameter_source ${PROJECT_NAME}_ros gtest_main)
  target_compile_definitions(test_parameter_source PRIVATE WHEELCHAIR_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  catkin_add_gtest(test_filter_host_parameters test/gtest/test_filter_host_parameters.cpp)
  target_link_libraries(test_filter_host_parameters ${PROJECT_NAME}_ros gtest_main)
  catkin_add_gtest(test_navsat_parameters test/gtest/test_navsat_parameters.cpp)
  target_link_libraries(test_navsat_parameters ${PROJECT_NAME}_navsat_ros ${PROJECT_NAME}_ros gtest_main)
  catkin_add_gtest(test_cycle_sleep_policy test/gtest/test_cycle_sleep_policy.cpp)
  target_link_libraries(test_cycle_sleep_policy ${PROJECT_NAME}_loop gtest_main)
  catkin_add_gtest(test_network_thread_clock test/gtest/test_network_thread_clock.cpp)
  target_link_libraries(test_network_thread_clock ${PROJECT_NAME}_ros gtest_main)

  catkin_add_gtest(test_chair_model
    test/gtest/test_chair_model.cpp
    test/gtest/test_chair_model_degrade.cpp
    test/gtest/test_chair_bias_states.cpp
    test/gtest/test_chair_compass_offset.cpp
    test/gtest/test_compass_model.cpp
    test/gtest/test_gps_error_models.cpp
    test/gtest/test_magnetic_field_check.cpp
    test/gtest/test_multipath_step_detector.cpp
    test/gtest/test_still_gyro_average.cpp
    test/gtest/test_wheel_odometry_model.cpp
    test/gtest/test_yaw_consistency_gate.cpp
    test/gtest/test_zero_velocity_detector.cpp
  )
  target_link_libraries(test_chair_model ${PROJECT_NAME}_chair gtest_main)
  catkin_add_gtest(test_bag_writer test/gtest/test_bag_writer.cpp)
  target_link_libraries(test_bag_writer ${PROJECT_NAME}_offline gtest_main)
  catkin_add_gtest(test_navsat_transform test/gtest/test_navsat_transform.cpp)
  target_link_libraries(test_navsat_transform ${PROJECT_NAME}_navsat gtest_main)
  catkin_add_gtest(test_encoder_protocol test/gtest/test_encoder_protocol.cpp)
  target_include_directories(test_encoder_protocol PRIVATE firmware/galileo_encoders)
  target_compile_definitions(test_encoder_protocol PRIVATE
    GOLDEN_FRAMES_PATH="${CMAKE_CURRENT_SOURCE_DIR}/test/data/galileo_golden_frames.txt")
  target_link_libraries(test_encoder_protocol gtest_main)

  add_rostest(test/rostest/ekf_node_interfaces.test)
  add_rostest(test/rostest/ekf_node_jackal_bag.test)
  add_rostest(test/rostest/ekf_node_bad_parameters.test)
  add_rostest(test/rostest/ekf_node_simulated_clock.test)
  add_rostest(test/rostest/ekf_node_unlatched_tf_static.test)
  add_rostest(test/rostest/ekf_node_late_measurement.test)
  add_rostest(test/rostest/ekf_offline_matches_node.test)
  add_rostest(test/rostest/encoder_odometry_pty.test)
  add_rostest(test/rostest/orientus_driver_pty.test)
  add_rostest(test/rostest/nmea_gps_driver_pty.test)
  add_rostest(test/rostest/driver_publishers.test)
  add_rostest(test/rostest/navsat_transform_node.test)
  add_rostest(test/rostest/filter_host.test)
  add_rostest(test/rostest/simulated_indoor.test)
  add_rostest(test/rostest/simulated_outdoor.test)
  add_rostest(test/rostest/simulated_faults.test)
  # The same on the usual roscpp loop (event_loop: roscpp, docs/design/event_loop.md).
  foreach(loop_test ekf_node_jackal_bag simulated_indoor simulated_outdoor simulated_faults)
    add_rostest(test/rostest/${loop_test}.test ARGS event_loop:=roscpp)
  endforeach()
  add_rostest(test/rostest/rviz_screenshot.test)
endif()
