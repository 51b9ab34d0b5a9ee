# station: the operator's program. Command line, logging and files; the engine does the work.
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(assimp REQUIRED)

# Scenes as plain data, the session's scene, and the one file with GL code (EGL off-screen).
add_library(nbv_render STATIC
  src/render/scene.cpp
  src/render/session_scene.cpp
  src/render/session_model.cpp
  src/session_summary.cpp
  src/render/gl_renderer.cpp
  src/render/mesh_export.cpp
  src/render/session_ratings.cpp
  src/render/session_views.cpp
)
target_include_directories(nbv_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_render PUBLIC nbv::drivers ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE OpenGL::EGL OpenGL::OpenGL assimp::assimp)

# The web station: supervised exploration and review served over HTTP (cpp-httplib from Debian
# has no CMake config; its pkg-config defines change the library's layout, so link through it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
add_library(nbv_web STATIC
  src/web/station_backend.cpp
  src/web/operator_loop.cpp
  src/web/operator_loop_publish.cpp
  src/web/review_backend.cpp
  src/web/live_views.cpp
  src/web/command_bodies.cpp
  src/web/front_door.cpp
  src/web/request_checks.cpp
  src/web/web_commands.cpp
  src/web/web_server.cpp
  src/exploration_summary.cpp
  src/live_session.cpp
  src/run_options.cpp
  src/checkpoint_json.cpp
)
target_include_directories(nbv_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_web PUBLIC nbv_render nbv::drivers spdlog::spdlog nlohmann_json::nlohmann_json
  PkgConfig::HTTPLIB Threads::Threads)

add_library(nbv_station_cli STATIC
  src/cli_support.cpp
  src/world_options.cpp
  src/robot_options.cpp
  src/commands/scan_command.cpp
  src/commands/rosi_commands.cpp
  src/commands/camera_commands.cpp
  src/commands/register_command.cpp
  src/commands/replay_command.cpp
  src/commands/replay_bag.cpp
  src/commands/explore_command.cpp
  src/commands/explore_run.cpp
  src/commands/explore_resume.cpp
  src/commands/explore_rig.cpp
  src/commands/sim_robot_command.cpp
  src/commands/session_commands.cpp
  src/commands/render_command.cpp
  src/commands/export_command.cpp
  src/commands/review_command.cpp
  src/commands/suite_command.cpp
  src/commands/reregister_command.cpp
  src/commands/gains_command.cpp
  src/suite/child_process.cpp
  src/suite/suite_table.cpp
  src/suite/suite_report.cpp
  src/commands/command_files.cpp
  src/session_dir.cpp
  src/signal_watch.cpp
  src/registration_options.cpp
)
target_include_directories(nbv_station_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(nbv_station_cli PUBLIC
  NBV_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(nbv_station_cli PUBLIC nbv::drivers nbv_render nbv_web CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json nbv_building_plan)

if(TARGET nbv_ros)
  target_sources(nbv_station_cli PRIVATE src/commands/ros_mission_views.cpp)
  target_link_libraries(nbv_station_cli PUBLIC nbv::ros)
  target_compile_definitions(nbv_station_cli PUBLIC NBV_HAVE_ROS)
endif()

add_executable(station src/main.cpp)
target_link_libraries(station PRIVATE nbv_station_cli)
