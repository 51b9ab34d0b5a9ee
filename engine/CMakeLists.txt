# engine: the pure core. Eigen (and Ceres for the pose graph, privately): no files, sockets, GL,
# logging or printing.
find_package(Ceres REQUIRED)
add_library(nbv_engine
  src/math/random.cpp
  src/math/nelder_mead.cpp
  src/math/minimum_delay_fit.cpp
  src/acquisition/rosi_geometry.cpp
  src/acquisition/depth_image.cpp
  src/acquisition/invalid_points.cpp
  src/acquisition/point_grid.cpp
  src/acquisition/mean_filter.cpp
  src/acquisition/triangulation.cpp
  src/acquisition/colorize.cpp
  src/acquisition/camera_texture.cpp
  src/acquisition/camera_calibration.cpp
  src/acquisition/pipeline.cpp
  src/acquisition/rosi_assembly.cpp
  src/acquisition/cloud_image.cpp
  src/acquisition/rosi_calibration.cpp
  src/registration/surfel_cloud.cpp
  src/registration/voxel_hash.cpp
  src/registration/icp.cpp
  src/registration/icp_information.cpp
  src/registration/remission_gradients.cpp
  src/registration/loop_closing.cpp
  src/registration/point_normals.cpp
  src/registration/scan_map.cpp
  src/registration/scan_map_graph.cpp
  src/registration/scan_map_judge.cpp
  src/registration/scan_map_register.cpp
  src/registration/free_space.cpp
  src/registration/pose_graph.cpp
  src/registration/map_loop_closing.cpp
  src/planning/attributed_grid.cpp
  src/planning/map_grid.cpp
  src/planning/view_rating.cpp
  src/planning/grid_path.cpp
  src/planning/doors.cpp
  src/exploration/proposal.cpp
  src/exploration/nbv_planner.cpp
  src/exploration/nbv_planner_doors.cpp
  src/exploration/frontier_planner.cpp
  src/exploration/remaining_unknown.cpp
  src/exploration/mission.cpp
  src/exploration/mission_images.cpp
  src/exploration/mission_checkpoint.cpp
  src/exploration/mission_devices.cpp
  src/exploration/mission_log.cpp
  src/exploration/mission_motion.cpp
  src/exploration/odometry_uncertainty.cpp
  src/exploration/localizer.cpp
  src/robot_description.cpp
  src/sensors.cpp
  src/acquisition/camera_model.cpp
)
add_library(nbv::engine ALIAS nbv_engine)
target_include_directories(nbv_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Private headers shared by the engine's folders (fixed_text.hpp).
target_include_directories(nbv_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_engine PUBLIC Eigen3::Eigen PRIVATE Ceres::ceres)
