# drivers/ros: the ROS 1 bridge (roscpp from Debian 12's packages, found by pkg-config; the
# messages are header-only). Built only where drivers/CMakeLists.txt found roscpp.
add_library(nbv_ros
  src/ros_node.cpp
  src/ros_base.cpp
  src/sim_robot_node.cpp
  src/goal_follower.cpp
  src/ros_scanner.cpp
  src/ros_cloud_scanner.cpp
  src/ros_camera.cpp
  src/mission_publisher.cpp
  src/operator_topics.cpp
  src/rosi_lines.cpp
  src/rosi_frames.cpp
  src/cloud_conversions.cpp
  src/camera_undistortion.cpp
  src/session_bag.cpp
  src/session_bag_recorder.cpp
  src/urdf_robot.cpp
  src/tilt_lines.cpp
)
add_library(nbv::ros ALIAS nbv_ros)
target_include_directories(nbv_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nbv_ros PUBLIC nbv::drivers
  PRIVATE PkgConfig::NBV_ROS ${NBV_ROSBAG_STORAGE_LIBRARY} console_bridge boost_filesystem nlohmann_json::nlohmann_json)
target_include_directories(nbv_ros SYSTEM PRIVATE ${NBV_ROSBAG_INCLUDE_DIRS})
# ROS 1's generated message headers rebind std::allocator<void>, which C++20 removed: the files
# that include them are C++17 (the bridge's headers include none, so its users stay C++20).
set_target_properties(nbv_ros PROPERTIES CXX_STANDARD 17)
