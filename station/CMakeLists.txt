# station: the operator's program. Command line, logging and files; the engine does the work.
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(nbv_station_cli STATIC
  src/cli_support.cpp
  src/world_options.cpp
  src/commands/scan_command.cpp
  src/commands/register_command.cpp
  src/commands/replay_command.cpp
  src/commands/explore_command.cpp
  src/commands/session_commands.cpp
  src/exploration_summary.cpp
  src/session_dir.cpp
  src/registration_options.cpp
)
target_include_directories(nbv_station_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(nbv_station_cli PUBLIC
  NBV_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(nbv_station_cli PUBLIC nbv::drivers CLI11::CLI11 spdlog::spdlog
  nlohmann_json::nlohmann_json)

add_executable(station src/main.cpp)
target_link_libraries(station PRIVATE nbv_station_cli)
