# ctest labels: unit (gtest), cli (the binary on good and bad input), io (OpenVDB read back with
# /usr/bin/python3 + pyopenvdb), schema (JSON Schema against configs/), gpu (skips without a GPU),
# regression (stored results of tests/regression/scenes/), blender (a real Blender; skips without).
find_package(GTest REQUIRED)
include(GoogleTest)

# ctest -j N runs several OpenMP programs at once on N cores. libgomp's default wait policy
# spins between parallel regions, so oversubscribed tests slowed each other down by 3-5x
# (examples: 11.7 s alone, 58.8 s beside cli and stability_extremes on the 2-core VM; 300 s,
# a timeout, on CI). Sleeping waiters make that 18.3 s (docs/batch.md, several runs on the
# same cores).
set(BUBBLESIM_TEST_ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

add_executable(bubblesim_unit_tests
  unit/test_grid.cpp
  unit/test_json_object.cpp
  unit/test_scene_parser.cpp
  unit/test_parameters.cpp
  unit/test_scene_source.cpp
  unit/test_printable_text.cpp
  unit/test_sweep.cpp
  unit/test_shape_sdf.cpp
  unit/test_height_function_curvature.cpp
  unit/test_initial_interfaces.cpp
  unit/test_time_step_limits.cpp
  unit/test_simulation.cpp
  unit/test_stage_plan.cpp
  unit/test_frame_writer.cpp
  unit/test_run_report.cpp
  unit/test_region_statistics.cpp
  unit/test_poisson_mgpcg.cpp
  unit/test_advection.cpp
  unit/test_viscosity.cpp
  unit/test_velocity_advection.cpp
  unit/test_mls_surface.cpp
  unit/test_surface_sph.cpp
  unit/test_velocity_expression.cpp
  unit/test_prescribed_velocity.cpp)
target_link_libraries(bubblesim_unit_tests PRIVATE bubblesim_pipeline bubblesim_cpu bubblesim_io bubblesim_core OpenVDB::openvdb
                                                   GTest::gtest_main bubblesim_warnings)
target_compile_definitions(bubblesim_unit_tests PRIVATE
  BUBBLESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(bubblesim_unit_tests PROPERTIES LABELS unit ENVIRONMENT ${BUBBLESIM_TEST_ENVIRONMENT}
                     DISCOVERY_TIMEOUT 60)

# Small variants of the validation cases (docs/references.md); full sizes run in tools/ studies.
add_executable(bubblesim_validation_tests
  validation/test_static_bubble.cpp
  validation/test_curvature_circle.cpp
  validation/test_spray_and_volume.cpp
  validation/test_topology.cpp
  validation/test_emitters.cpp
  validation/test_liquid_sources.cpp
  validation/test_region_parallel.cpp
  validation/test_film_particles.cpp)
target_link_libraries(bubblesim_validation_tests PRIVATE bubblesim_pipeline bubblesim_cpu bubblesim_io
                                                         bubblesim_core OpenVDB::openvdb
                                                         GTest::gtest_main bubblesim_warnings)
target_compile_definitions(bubblesim_validation_tests PRIVATE
  BUBBLESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(bubblesim_validation_tests PROPERTIES LABELS validation
                     ENVIRONMENT ${BUBBLESIM_TEST_ENVIRONMENT} DISCOVERY_TIMEOUT 60)

set(BUBBLESIM_PYTHON /usr/bin/python3)
# A Python test: python_test(NAME SCRIPT LABEL TIMEOUT ARG...) runs SCRIPT (relative to tests/)
# with the arguments given, under that label and timeout.
function(python_test name script label timeout)
  add_test(NAME ${name} COMMAND ${BUBBLESIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                                           ENVIRONMENT ${BUBBLESIM_TEST_ENVIRONMENT})
endfunction()

set(BUBBLESIM_BINARY $<TARGET_FILE:bubblesim>)
python_test(hysing_quick validation/test_hysing_quick.py validation 600 ${BUBBLESIM_BINARY})
python_test(oscillating_drop validation/test_oscillating_drop.py validation 300 ${BUBBLESIM_BINARY})
python_test(cli cli/test_cli.py cli 300 ${BUBBLESIM_BINARY})
python_test(cli_output_folder cli/test_output_folder.py cli 300 ${BUBBLESIM_BINARY})
python_test(cli_messages cli/test_messages.py cli 120 ${BUBBLESIM_BINARY})
python_test(cli_disk_full cli/test_disk_full.py cli 240 ${BUBBLESIM_BINARY})
python_test(cli_handed_files cli/test_handed_files.py cli 120 ${BUBBLESIM_BINARY})
python_test(stability_extremes stability/test_extremes.py validation 600 ${BUBBLESIM_BINARY})
python_test(examples examples/test_examples.py validation 300 ${BUBBLESIM_BINARY})
# Tiny scenes whose last frames are stored in tests/regression/expected/ and compared within
# float rounding: a refactor that changes results fails here (tests/regression/README.md).
python_test(regression regression/test_regression.py regression 300 ${BUBBLESIM_BINARY})
python_test(stands_alone repository/test_stands_alone.py repository 60 ${PROJECT_SOURCE_DIR})
python_test(vdb_roundtrip io/test_vdb_roundtrip.py io 300 ${BUBBLESIM_BINARY})
python_test(report_volumes io/test_report_volumes.py io 300 ${BUBBLESIM_BINARY})
python_test(preview io/test_preview.py io 120 ${BUBBLESIM_BINARY})
python_test(plateau_angles io/test_plateau_angles.py io 300 ${BUBBLESIM_BINARY})
python_test(default_surface render/test_default_surface.py validation 600 ${BUBBLESIM_BINARY})
python_test(scene_schema schema/test_schema.py schema 300 ${PROJECT_SOURCE_DIR}/configs
            ${BUBBLESIM_BINARY})
python_test(blender render/test_blender.py blender 600 ${BUBBLESIM_BINARY})
# Exit code 77 means "no blender on PATH" (BUBBLESIM_BLENDER=1 bash tools/setup.sh installs it).
set_tests_properties(blender PROPERTIES SKIP_RETURN_CODE 77)
python_test(gpu_backend gpu/test_gpu_backend.py gpu 300 ${BUBBLESIM_BINARY})
# Exit code 77 means "no GPU here": reported as skipped, with the script's message.
set_tests_properties(gpu_backend PROPERTIES SKIP_RETURN_CODE 77)

# CUDA kernels against their CPU twins on random inputs; each test skips (GTEST_SKIP) without a GPU.
if(BUBBLESIM_HAVE_CUDA)
  foreach(twin poisson_mgpcg advection viscosity_cg)
    add_executable(test_${twin}_gpu gpu/test_${twin}_gpu.cpp)
    target_link_libraries(test_${twin}_gpu PRIVATE bubblesim_cuda bubblesim_cpu bubblesim_core
                                                   GTest::gtest_main bubblesim_warnings)
    gtest_discover_tests(test_${twin}_gpu PROPERTIES LABELS gpu ENVIRONMENT ${BUBBLESIM_TEST_ENVIRONMENT}
                         SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
