# libFuzzer targets for every reader of outside bytes: recorded scans (PCD in its three
# encodings, PLY ascii and binary with faces, 3DTK .3d and .pose), a session's poses.json,
# summary.json, grid.yaml, mission checkpoint (resume.json) and journal's begin record, a robot file (with its
# RoSi devices and their calibration file), and the web
# station's command bodies, and the LMS2xx scanner's telegrams. A project of its own, built with clang (Debian's clang 14 carries libFuzzer):
#
#   CXX=clang++ cmake -S tests/fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz -j2
#   tests/fuzz/run.sh build-fuzz 60        # each target for 60 s on its corpus (tests/fuzz/corpus)
#
# Each target links the readers' own sources with -fsanitize=fuzzer,address,undefined; a reader
# may throw FileError (the bad file named), and anything else it does (another exception, a
# crash, a leak, undefined behaviour) is a finding. docs/FUZZING.md has the figures.
cmake_minimum_required(VERSION 3.22)
project(nbv_fuzz CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): CXX=clang++ cmake -S tests/fuzz -B build-fuzz")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

set(NBV_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(NBV_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(nbv_fuzz_readers STATIC
  ${NBV_ROOT}/drivers/src/io/recorded_scans.cpp
  ${NBV_ROOT}/drivers/src/io/read_3dtk.cpp
  ${NBV_ROOT}/drivers/src/io/file_bytes.cpp
  ${NBV_ROOT}/drivers/src/io/read_pcd.cpp
  ${NBV_ROOT}/drivers/src/io/read_ply.cpp
  ${NBV_ROOT}/drivers/src/io/session_files.cpp
  ${NBV_ROOT}/drivers/src/io/scan_files.cpp
  ${NBV_ROOT}/drivers/src/io/yaml_subset.cpp
  ${NBV_ROOT}/drivers/src/io/robot_files.cpp
  ${NBV_ROOT}/drivers/src/io/rosi_files.cpp
  ${NBV_ROOT}/drivers/src/io/base_device_files.cpp
  ${NBV_ROOT}/engine/src/robot_description.cpp)
target_include_directories(nbv_fuzz_readers PUBLIC ${NBV_ROOT}/drivers/include ${NBV_ROOT}/engine/include
                                                   ${NBV_ROOT}/drivers/src/io)
target_link_libraries(nbv_fuzz_readers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(nbv_fuzz_readers PUBLIC ${NBV_SANITIZE} -fsanitize=fuzzer-no-link)

# The web station's command bodies: pure functions of the bytes (station/src/web/command_bodies).
add_library(nbv_fuzz_web STATIC ${NBV_ROOT}/station/src/web/command_bodies.cpp)
target_include_directories(nbv_fuzz_web PUBLIC ${NBV_ROOT}/station/src)
target_link_libraries(nbv_fuzz_web PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(nbv_fuzz_web PUBLIC ${NBV_SANITIZE} -fsanitize=fuzzer-no-link)

# The session files the station reads besides the images: summary.json, grid.yaml, the mission
# checkpoint (resume.json) and the journal's begin record, with the engine's enum names they use.
add_library(nbv_fuzz_session STATIC ${NBV_ROOT}/station/src/session_summary.cpp ${NBV_ROOT}/station/src/checkpoint_json.cpp
  ${NBV_ROOT}/station/src/run_options.cpp
  ${NBV_ROOT}/engine/src/exploration/proposal.cpp ${NBV_ROOT}/engine/src/exploration/mission_log.cpp)
target_include_directories(nbv_fuzz_session PUBLIC ${NBV_ROOT}/station/src ${NBV_ROOT}/engine/include ${NBV_ROOT}/drivers/include)
target_link_libraries(nbv_fuzz_session PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(nbv_fuzz_session PUBLIC ${NBV_SANITIZE} -fsanitize=fuzzer-no-link)

# The LMS2xx telegram layer (drivers/src/lms): what a scanner's serial line delivers.
add_library(nbv_fuzz_devices STATIC ${NBV_ROOT}/drivers/src/lms/lms2xx_telegram.cpp ${NBV_ROOT}/drivers/src/lms/serial_port.cpp)
target_include_directories(nbv_fuzz_devices PUBLIC ${NBV_ROOT}/drivers/include ${NBV_ROOT}/engine/include)
target_link_libraries(nbv_fuzz_devices PUBLIC Eigen3::Eigen)
target_compile_options(nbv_fuzz_devices PUBLIC ${NBV_SANITIZE} -fsanitize=fuzzer-no-link)

foreach(target pcd ply threedtk pose poses_json robot_yaml command_body summary_json grid_yaml checkpoint journal_begin
               lms_telegram)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE nbv_fuzz_readers nbv_fuzz_web nbv_fuzz_session nbv_fuzz_devices)
  target_compile_options(fuzz_${target} PRIVATE ${NBV_SANITIZE} -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE ${NBV_SANITIZE} -fsanitize=fuzzer)
endforeach()
