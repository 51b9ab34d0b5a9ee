# drivers: the simulated building and robot (Embree, assimp, OpenCV) and scan files.
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(nbv_drivers
  src/world/world_mesh.cpp
  src/world/world_loader.cpp
  src/world/world_obj_writer.cpp
  src/world/floor.cpp
  src/sim/ray_caster.cpp
  src/sim/obstacle_map.cpp
  src/sim/simulated_robot.cpp
  src/sim/simulated_scanner.cpp
  src/sim/simulated_camera.cpp
  src/sim/simulated_base.cpp
  src/io/scan_files.cpp
  src/io/recorded_scans.cpp
  src/io/read_3dtk.cpp
  src/io/file_bytes.cpp
  src/io/read_pcd.cpp
  src/io/read_ply.cpp
  src/io/session_files.cpp
  src/io/journal_files.cpp
  src/io/grid_files.cpp
  src/io/yaml_subset.cpp
  src/io/robot_files.cpp
  src/io/rosi_files.cpp
  src/io/camera_device_files.cpp
  src/io/base_device_files.cpp
  src/sim/model_evaluation.cpp
  src/sim/pose_errors.cpp
  src/lms/lms2xx_telegram.cpp
  src/lms/serial_port.cpp
  src/lms/lms200.cpp
  src/lms/rotation_unit.cpp
  src/lms/rosi_scanner.cpp
  src/camera/camera_intrinsics.cpp
  src/camera/video_camera.cpp
  src/base/line_base.cpp
  src/sim/simulated_lms200.cpp
  src/sim/simulated_rotation_unit.cpp
  src/sim/simulated_line_base.cpp
  src/sim/segment_odometry.cpp
)
add_library(nbv::drivers ALIAS nbv_drivers)
target_include_directories(nbv_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(nbv_drivers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(nbv_drivers
  PUBLIC nbv::engine ${OpenCV_LIBS}
  PRIVATE embree assimp::assimp TBB::tbb nlohmann_json::nlohmann_json)

# The ROS 1 bridge, where roscpp, tf2_ros, urdfdom and rosbag_storage are installed (scripts/setup.sh
# installs them). Debian's rosbag_storage.pc requires a pluginlib.pc that Debian's (ROS 2)
# pluginlib does not ship, so rosbag_storage is found by its library and headers: rosbag/bag.h
# includes pluginlib, which includes class_loader, rcpputils, rcutils and ament_index_cpp, each
# in ROS 2's /usr/include/NAME/NAME layout.
if(NBV_WITH_ROS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NBV_ROS QUIET IMPORTED_TARGET GLOBAL roscpp tf2_ros roslz4 urdfdom)
  find_library(NBV_ROSBAG_STORAGE_LIBRARY rosbag_storage)
  find_path(NBV_ROSBAG_INCLUDE_DIR rosbag/bag.h)
  set(NBV_ROSBAG_INCLUDE_DIRS)
  foreach(header pluginlib/class_loader.hpp class_loader/multi_library_class_loader.hpp
                 rcpputils/shared_library.hpp rcutils/allocator.h ament_index_cpp/get_package_prefix.hpp)
    get_filename_component(part ${header} DIRECTORY)
    find_path(NBV_${part}_INCLUDE_DIR ${header} PATHS /usr/include/${part} NO_DEFAULT_PATH)
    if(NBV_${part}_INCLUDE_DIR)
      list(APPEND NBV_ROSBAG_INCLUDE_DIRS ${NBV_${part}_INCLUDE_DIR})
    else()
      set(NBV_ROSBAG_STORAGE_LIBRARY NBV_ROSBAG_STORAGE_LIBRARY-NOTFOUND)
    endif()
  endforeach()
  if(NBV_ROS_FOUND AND NBV_ROSBAG_STORAGE_LIBRARY AND NBV_ROSBAG_INCLUDE_DIR)
    message(STATUS "ROS 1: roscpp ${NBV_ROS_roscpp_VERSION}, rosbag_storage: building drivers/ros")
    add_subdirectory(ros)
  else()
    message(STATUS "ROS 1: roscpp, tf2_ros, urdfdom or rosbag_storage not found: drivers/ros is not built (scripts/setup.sh installs them)")
  endif()
endif()
