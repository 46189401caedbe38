# The scene-parser fuzz target (tools/fuzz.sh): a configure of its own with clang and
# -DBUBBLESIM_FUZZ=ON. The scene library is compiled with libFuzzer's coverage instrumentation
# and AddressSanitizer (leaks included) plus UndefinedBehaviorSanitizer, which aborts on the first
# report so that libFuzzer counts it as a crash.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BUBBLESIM_FUZZ=ON needs clang for libFuzzer: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does)")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_subdirectory(${PROJECT_SOURCE_DIR}/core ${CMAKE_CURRENT_BINARY_DIR}/core)

add_executable(fuzz_scene_parser fuzz_scene_parser.cpp)
target_link_libraries(fuzz_scene_parser PRIVATE bubblesim_scene bubblesim_warnings)
target_link_options(fuzz_scene_parser PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_scene_parser PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
