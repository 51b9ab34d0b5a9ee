# The built-in building is made by a generator; its output is kept in assets/worlds/ and a test
# checks that the generator still writes exactly those bytes. Regenerate on purpose with:
#   cmake --build build --target regenerate_building
find_package(nlohmann_json 3 REQUIRED)
add_library(nbv_building_plan STATIC
  generator/building_plan.cpp
  generator/procedural_textures.cpp
  generator/random_layout.cpp
  generator/random_furniture.cpp
  generator/random_building.cpp
  generator/random_layout_facts.cpp)
target_include_directories(nbv_building_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/generator)
target_link_libraries(nbv_building_plan PUBLIC nbv::drivers nlohmann_json::nlohmann_json)

add_executable(nbv_make_building generator/make_building.cpp)
target_link_libraries(nbv_make_building PRIVATE nbv_building_plan)

# Seeded random buildings for the exploration suite (docs/SUITE.md): nbv_make_random_building SEED DIR
add_executable(nbv_make_random_building generator/make_random_building.cpp)
target_link_libraries(nbv_make_random_building PRIVATE nbv_building_plan)

add_custom_target(regenerate_building
  COMMAND nbv_make_building ${CMAKE_CURRENT_SOURCE_DIR}/worlds
  DEPENDS nbv_make_building
  COMMENT "Writing the built-in building to assets/worlds/")
