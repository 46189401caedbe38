add_executable(bubblesim
  main.cpp
  run_command.cpp
  validate_command.cpp
  sweep_command.cpp
  info_command.cpp
  output_folder.cpp
  scene_loading.cpp
  scene_summary.cpp
  backend.cpp
  progress.cpp
  thread_limit.cpp)
target_link_libraries(bubblesim PRIVATE bubblesim_pipeline bubblesim_cpu bubblesim_io bubblesim_core CLI11::CLI11 TBB::tbb
                                        OpenMP::OpenMP_CXX bubblesim_warnings)
if(BUBBLESIM_HAVE_CUDA)
  target_link_libraries(bubblesim PRIVATE bubblesim_cuda)
  target_compile_definitions(bubblesim PRIVATE BUBBLESIM_HAVE_CUDA=1)
endif()
set_target_properties(bubblesim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
