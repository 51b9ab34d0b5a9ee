find_package(GTest REQUIRED)
find_package(assimp REQUIRED)
include(GoogleTest)

# Tests that need a display-free environment only; each executable mirrors a source folder.
# NBV_TEST_FILTER, where set, leaves the tests it excludes (a --gtest_filter) to be added apart.
function(nbv_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main nbv_test_support)
  target_compile_definitions(${name} PRIVATE
    NBV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    NBV_ASSETS_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/assets")
  # A guard against hangs, never a timing check; NBV_TEST_TIMEOUT raises it for one executable.
  set(timeout 600)
  if(DEFINED NBV_TEST_TIMEOUT)
    set(timeout ${NBV_TEST_TIMEOUT})
  endif()
  if(NBV_SANITIZE)  # ASan and UBSan run the suite about 2-4 times slower
    math(EXPR timeout "${timeout} * 4")
  endif()
  set(filter "*")
  if(DEFINED NBV_TEST_FILTER)
    set(filter ${NBV_TEST_FILTER})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER ${filter} PROPERTIES TIMEOUT ${timeout})
  set(nbv_test_timeout ${timeout} PARENT_SCOPE)
endfunction()

add_library(nbv_test_support STATIC support/test_worlds.cpp support/freiburg_corridor.cpp)
target_include_directories(nbv_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(nbv_test_support PUBLIC nbv::drivers GTest::gtest)
target_compile_definitions(nbv_test_support PRIVATE
  NBV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  NBV_ASSETS_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/assets")

nbv_test(engine_tests
  engine/test_math.cpp
  engine/test_rosi_geometry.cpp
  engine/test_invalid_points.cpp
  engine/test_mean_filter.cpp
  engine/test_triangulation.cpp
  engine/test_colorize.cpp
  engine/test_rosi_assembly.cpp
  engine/test_cloud_image.cpp)

nbv_test(drivers_tests
  drivers/test_world_loader.cpp
  drivers/test_world_formats.cpp
  drivers/test_simulated_scanner.cpp
  drivers/test_simulated_camera.cpp
  drivers/test_simulated_base.cpp drivers/test_segment_odometry.cpp drivers/test_grid_picture.cpp
  drivers/test_simulated_faults.cpp
  drivers/test_model_evaluation.cpp drivers/test_pose_errors.cpp
  drivers/test_builtin_building.cpp
  drivers/test_random_buildings.cpp
  drivers/test_robot_files.cpp
  drivers/test_camera_calibration.cpp
  drivers/test_lms2xx_telegram.cpp
  drivers/test_serial_port.cpp
  drivers/test_lms200.cpp
  drivers/test_rotation_unit.cpp
  drivers/test_rosi_scanner.cpp
  drivers/test_camera_devices.cpp
  drivers/test_line_base.cpp)
target_link_libraries(drivers_tests PRIVATE nbv_building_plan assimp::assimp)

nbv_test(registration_tests
  registration/test_voxel_hash.cpp
  registration/test_surface_noise.cpp
  registration/test_icp_simulated.cpp
  registration/test_loop_closing.cpp
  registration/test_real_data.cpp
  registration/test_scan_map.cpp
  registration/test_ablation.cpp
  registration/test_free_space.cpp
  registration/test_corridor_axis.cpp
  registration/test_tiled_corridor.cpp)
target_link_libraries(registration_tests PRIVATE nbv_building_plan)

nbv_test(planning_tests
  planning/test_attributed_grid.cpp
  planning/test_view_rating.cpp
  planning/test_grid_path.cpp
  planning/test_doors.cpp)

# Whole missions. The ExplorationBuiltin tests share one mission of the built-in building (and
# the last adds the baseline's): one CTest test runs them in one process, so the mission is
# simulated once (3-6 minutes on 2 cores beside the other tests).
set(NBV_TEST_TIMEOUT 1200)
set(NBV_TEST_FILTER "-ExplorationBuiltin.*")
nbv_test(exploration_tests
  exploration/test_nbv_planner.cpp
  exploration/test_exploration_builtin.cpp
  exploration/test_mission_operator.cpp
  exploration/test_mission_checkpoint.cpp
  exploration/test_mission_devices.cpp
  exploration/test_mission_look_back.cpp
  exploration/test_mission_graph.cpp
  exploration/test_mission_agreement.cpp
  exploration/test_odometry_uncertainty.cpp
  exploration/test_localizer.cpp)
add_test(NAME ExplorationBuiltin COMMAND exploration_tests --gtest_filter=ExplorationBuiltin.*)
set_tests_properties(ExplorationBuiltin PROPERTIES TIMEOUT ${nbv_test_timeout})
unset(NBV_TEST_FILTER)
unset(NBV_TEST_TIMEOUT)
target_link_libraries(exploration_tests PRIVATE nbv_building_plan)

# PCL reads our PCD files back: an independent oracle for the writer.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
nbv_test(scan_files_tests drivers/test_scan_files.cpp drivers/test_recorded_scans.cpp
  drivers/test_session_files.cpp)
target_include_directories(scan_files_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(scan_files_tests PRIVATE ${PCL_LIBRARIES})

nbv_test(station_tests station/test_station_cli.cpp station/test_station_registration_cli.cpp
  station/test_station_explore_cli.cpp station/test_station_gains_cli.cpp station/test_station_journal.cpp station/test_station_suite_cli.cpp station/test_suite_acceptance.cpp
  station/test_station_rosi_cli.cpp station/test_station_camera_cli.cpp station/test_station_devices_cli.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(station_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(station_tests PRIVATE NBV_STATION_EXE="$<TARGET_FILE:station>"
  NBV_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
add_dependencies(station_tests station)

# The renderer: scenes, snapshots of a small fixed session against goldens, `station render`.
nbv_test(render_tests station/test_render.cpp station/test_textures.cpp station/test_export.cpp station/test_review.cpp)
target_link_libraries(render_tests PRIVATE nbv_render assimp::assimp)
target_compile_definitions(render_tests PRIVATE
  NBV_STATION_EXE="$<TARGET_FILE:station>"
  NBV_TEST_SESSION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/sessions/room_a"
  NBV_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  NBV_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/test-output"
  NBV_JS_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/js")
add_dependencies(render_tests station)

# The web station: its HTTP API on a loopback port against a live exploration of a small world,
# and (with node and chromium) the page end to end in headless Chromium.
nbv_test(web_tests web/test_web_api.cpp web/test_web_cli.cpp web/test_web_hostile.cpp)
target_include_directories(web_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/web)
target_link_libraries(web_tests PRIVATE nbv_web nbv::engine)
target_compile_definitions(web_tests PRIVATE
  NBV_STATION_EXE="$<TARGET_FILE:station>"
  NBV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  NBV_TEST_SESSION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/sessions/room_a")
add_dependencies(web_tests station)

# The page end to end in Debian's headless Chromium through playwright-core (tests/js; installed
# by scripts/setup.sh test): stream, grid, an override by clicking, a door approval, the log.
find_program(NBV_NODE node)
find_program(NBV_CHROMIUM chromium)
if(NBV_NODE AND NBV_CHROMIUM AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/js/node_modules/playwright-core")
  add_test(NAME WebStation.EndToEndInChromium
    COMMAND ${NBV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/js/e2e_station.js $<TARGET_FILE:station>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/worlds/two_rooms.obj ${CMAKE_CURRENT_BINARY_DIR}/test-output/e2e)
  set_tests_properties(WebStation.EndToEndInChromium PROPERTIES TIMEOUT 600
    ENVIRONMENT "CHROMIUM=${NBV_CHROMIUM}")
else()
  message(WARNING "the browser test of the web station is left out: it needs node, chromium and "
                  "tests/js/node_modules (scripts/setup.sh test installs them)")
endif()

if(NBV_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# The ROS 1 bridge (where drivers/ros is built): a roscore of the test's own on loopback, the
# simulated robot as another process. C++17, as drivers/ros (ROS 1's message headers).
if(TARGET nbv_ros)
  nbv_test(ros_tests ros/test_goal_follower.cpp ros/test_rosi_frames.cpp ros/test_camera_undistortion.cpp ros/test_ros_base.cpp ros/test_ros_scanner.cpp ros/test_ros_explore.cpp ros/test_ros_bag.cpp ros/test_ros_mission.cpp ros/test_ros_two_hosts.cpp ros/test_urdf_robot.cpp ros/test_tilt_lines.cpp)
  target_link_libraries(ros_tests PRIVATE nbv::ros PkgConfig::NBV_ROS nbv_web)
  target_include_directories(ros_tests PRIVATE ${PROJECT_SOURCE_DIR}/drivers/ros/src)
  target_compile_definitions(ros_tests PRIVATE NBV_STATION_EXE="$<TARGET_FILE:station>")
  set_target_properties(ros_tests PROPERTIES CXX_STANDARD 17)
  add_dependencies(ros_tests station)
endif()
