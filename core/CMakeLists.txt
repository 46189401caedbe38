# core: what a simulation is, free of any backend. OpenVDB stays inside bubblesim_io and
# bubblesim_vdb_inspect.

file(READ ${PROJECT_SOURCE_DIR}/configs/default.json BUBBLESIM_DEFAULT_SCENE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/default.json)
configure_file(scene/default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

# muparser (Debian libmuparser-dev) evaluates the scene's velocity expressions; only
# scene/velocity_expression.cpp includes it.
find_path(MUPARSER_INCLUDE_DIR muParser.h REQUIRED)
find_library(MUPARSER_LIBRARY muparser REQUIRED)
add_library(bubblesim_muparser INTERFACE IMPORTED GLOBAL)
set_target_properties(bubblesim_muparser PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES ${MUPARSER_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES ${MUPARSER_LIBRARY})

# The scene format on its own, without Eigen, OpenMP or OpenVDB: all the fuzz build
# (BUBBLESIM_FUZZ, tools/fuzz.sh) compiles.
add_library(bubblesim_scene STATIC
  io/regular_file.cpp
  scene/json_object.cpp
  scene/scene.cpp
  scene/quality_preset.cpp
  scene/scene_parser.cpp
  scene/scene_source.cpp
  scene/sweep.cpp
  scene/velocity_expression.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
target_include_directories(bubblesim_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(bubblesim_scene PUBLIC JSON_DIAGNOSTICS=1)
target_link_libraries(bubblesim_scene
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE bubblesim_muparser bubblesim_warnings)

# `bubblesim info FILE.vdb`: the structural walk and the OpenVDB read, on their own so that the
# fuzz build (tests/fuzz/fuzz_vdb_info.cpp) compiles them without Eigen or OpenMP.
add_library(bubblesim_vdb_inspect STATIC
  io/isolated_call.cpp
  io/vdb_info.cpp
  io/vdb_structure.cpp)
target_include_directories(bubblesim_vdb_inspect PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bubblesim_vdb_inspect
  PUBLIC bubblesim_scene
  PRIVATE OpenVDB::openvdb bubblesim_warnings)
if(BUBBLESIM_FUZZ)
  return()
endif()

add_library(bubblesim_core STATIC
  regions/ellipsoid_distance.cpp
  regions/mode_shape_distance.cpp
  regions/shape_sdf.cpp
  regions/region_table.cpp
  regions/topology_event.cpp
  regions/interface_state.cpp
  regions/initial_interfaces.cpp
  regions/region_statistics.cpp
  particles/neighbour_grid.cpp
  sim/simulation.cpp
  sim/region_loss.cpp
  sim/stage_plan.cpp
  sim/time_step_limits.cpp
  sim/memory_estimate.cpp)
target_include_directories(bubblesim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bubblesim_core
  PUBLIC bubblesim_scene Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE bubblesim_warnings)

add_library(bubblesim_io STATIC
  io/atomic_file.cpp
  io/disk_space.cpp
  io/space_reserve.cpp
  io/checkpoint.cpp
  io/frame_writer.cpp
  io/particle_points.cpp
  io/film_points.cpp
  io/run_report.cpp
  io/machine_info.cpp
  io/process_memory.cpp)
target_compile_definitions(bubblesim_io PRIVATE BUBBLESIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(bubblesim_io
  PUBLIC bubblesim_core bubblesim_vdb_inspect
  PRIVATE OpenVDB::openvdb bubblesim_warnings)
