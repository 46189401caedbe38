# The fuzz targets (tools/fuzz.sh): a configure of its own with clang and -DBUBBLESIM_FUZZ=ON.
# Our libraries are compiled with libFuzzer's coverage instrumentation and AddressSanitizer (leaks
# included) plus UndefinedBehaviorSanitizer, which aborts on the first report so that libFuzzer
# counts it as a crash. OpenVDB is Debian's library, uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BUBBLESIM_FUZZ=ON needs clang for libFuzzer: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does)")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_subdirectory(${PROJECT_SOURCE_DIR}/core ${CMAKE_CURRENT_BINARY_DIR}/core)

# scene_parser: the scene text, --set and --vary up to the parsed Scene.
# vdb_info: `bubblesim info` on any bytes.
foreach(target scene_parser vdb_info)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()
target_link_libraries(fuzz_scene_parser PRIVATE bubblesim_scene bubblesim_warnings)
target_link_libraries(fuzz_vdb_info PRIVATE bubblesim_vdb_inspect bubblesim_warnings)
