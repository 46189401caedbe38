# Study tools (always built, CPU only): tools/study_*.py run them; results go to docs/validation/.
add_executable(study_curvature study_curvature.cpp)
add_executable(study_mode_curvature study_mode_curvature.cpp)
target_link_libraries(study_mode_curvature PRIVATE bubblesim_pipeline bubblesim_cpu bubblesim_core bubblesim_warnings)
target_compile_definitions(study_mode_curvature PRIVATE BUBBLESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(study_mode_curvature PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(study_curvature PRIVATE bubblesim_pipeline bubblesim_cpu bubblesim_core bubblesim_warnings)
target_compile_definitions(study_curvature PRIVATE BUBBLESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(study_curvature PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(study_surface_operators study_surface_operators.cpp)
target_link_libraries(study_surface_operators PRIVATE bubblesim_cpu bubblesim_core bubblesim_warnings)
set_target_properties(study_surface_operators PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Benchmarks (-DBUBBLESIM_BENCH=ON): never timed tests; results go to docs/performance.md.
if(NOT BUBBLESIM_BENCH)
  return()
endif()
if(BUBBLESIM_HAVE_CUDA)
  foreach(bench poisson advection)
    add_executable(bench_${bench} bench_${bench}.cpp)
    target_link_libraries(bench_${bench} PRIVATE bubblesim_cuda bubblesim_cpu bubblesim_core
                                                 bubblesim_warnings)
    set_target_properties(bench_${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  endforeach()
endif()

# The MLSLS particle stages (CPU, OpenMP).
add_executable(bench_mlsls bench_mlsls.cpp)
target_link_libraries(bench_mlsls PRIVATE bubblesim_cpu bubblesim_core bubblesim_warnings)
set_target_properties(bench_mlsls PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
