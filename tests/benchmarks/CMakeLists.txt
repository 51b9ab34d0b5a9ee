find_package(benchmark REQUIRED)
add_executable(acquisition_benchmarks acquisition_benchmarks.cpp)
target_link_libraries(acquisition_benchmarks PRIVATE benchmark::benchmark nbv_test_support)

find_package(PCL 1.13 REQUIRED COMPONENTS common filters surface registration features io search)
add_executable(pcl_peer_benchmarks pcl_peer_benchmarks.cpp)
target_include_directories(pcl_peer_benchmarks SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_peer_benchmarks PRIVATE benchmark::benchmark nbv_test_support ${PCL_LIBRARIES})
# GCC 12 warns inside PCL's own registration templates (Eigen/SSE loads in PCL code, not ours).
target_compile_options(pcl_peer_benchmarks PRIVATE -Wno-array-bounds -Wno-use-after-free)

add_executable(real_data_peer_benchmarks real_data_peer_benchmarks.cpp)
target_include_directories(real_data_peer_benchmarks SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(real_data_peer_benchmarks PRIVATE benchmark::benchmark nbv_test_support ${PCL_LIBRARIES})
target_compile_options(real_data_peer_benchmarks PRIVATE -Wno-array-bounds -Wno-use-after-free -Wno-maybe-uninitialized)

add_executable(corridor_axis_benchmarks corridor_axis_benchmarks.cpp)
target_include_directories(corridor_axis_benchmarks SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(corridor_axis_benchmarks PRIVATE benchmark::benchmark nbv_test_support ${PCL_LIBRARIES})
target_compile_options(corridor_axis_benchmarks PRIVATE -Wno-array-bounds -Wno-use-after-free -Wno-maybe-uninitialized)

# Open3D is an optional peer: benchmark-only, built where libopen3d-dev is installed.
find_package(Open3D QUIET)
if(Open3D_FOUND)
  add_executable(open3d_peer_benchmarks open3d_peer_benchmarks.cpp)
  target_link_libraries(open3d_peer_benchmarks PRIVATE benchmark::benchmark nbv_test_support Open3D::Open3D)
else()
  message(STATUS "Open3D not found: open3d_peer_benchmarks is not built (apt install libopen3d-dev)")
endif()

# small_gicp is an optional peer: benchmark-only, built where it is installed out of tree
# (../shared/peers/README.md) and NBV_SMALL_GICP_DIR names its install prefix.
set(NBV_SMALL_GICP_DIR "" CACHE PATH "small_gicp's install prefix, for small_gicp_peer_benchmarks")
if(NBV_SMALL_GICP_DIR)
  find_package(small_gicp QUIET PATHS ${NBV_SMALL_GICP_DIR} NO_DEFAULT_PATH)
endif()
if(small_gicp_FOUND)
  add_executable(small_gicp_peer_benchmarks small_gicp_peer_benchmarks.cpp)
  target_link_libraries(small_gicp_peer_benchmarks PRIVATE benchmark::benchmark nbv_test_support small_gicp::small_gicp)
else()
  message(STATUS "small_gicp not found: small_gicp_peer_benchmarks is not built (set NBV_SMALL_GICP_DIR)")
endif()

add_executable(planning_benchmarks planning_benchmarks.cpp)
target_link_libraries(planning_benchmarks PRIVATE benchmark::benchmark nbv_test_support)

add_executable(render_benchmarks render_benchmarks.cpp)
target_link_libraries(render_benchmarks PRIVATE benchmark::benchmark nbv_render)
target_compile_definitions(render_benchmarks PRIVATE
  NBV_TEST_SESSION_DIR="${PROJECT_SOURCE_DIR}/tests/data/sessions/room_a")

add_executable(web_benchmarks web_benchmarks.cpp)
target_include_directories(web_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests/web)
target_link_libraries(web_benchmarks PRIVATE benchmark::benchmark nbv_test_support nbv_web nbv::engine)
target_compile_definitions(web_benchmarks PRIVATE
  NBV_ASSETS_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}/assets")
