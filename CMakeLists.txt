cmake_minimum_required(VERSION 3.24)
project(bubblesim VERSION 0.1.0 LANGUAGES CXX)

# BUBBLESIM_CUDA: AUTO builds the CUDA backend when nvcc is found, ON requires it, OFF never.
set(BUBBLESIM_CUDA AUTO CACHE STRING "Build the CUDA backend (AUTO|ON|OFF)")
set_property(CACHE BUBBLESIM_CUDA PROPERTY STRINGS AUTO ON OFF)
option(BUBBLESIM_TESTS "Build the test suite" ON)
option(BUBBLESIM_BENCH "Build the benchmarks" OFF)
option(BUBBLESIM_WERROR "Treat compiler warnings as errors" OFF)
# A clang build of the scene and VDB-inspection libraries and their libFuzzer targets only
# (tools/fuzz.sh configures it).
option(BUBBLESIM_FUZZ "Build only the fuzz targets (clang, libFuzzer)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(BUBBLESIM_HAVE_CUDA OFF)
if(NOT BUBBLESIM_CUDA STREQUAL "OFF")
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90) # H100 / H200
    endif()
    set(CMAKE_CUDA_RUNTIME_LIBRARY Static)
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
    set(BUBBLESIM_HAVE_CUDA ON)
  elseif(BUBBLESIM_CUDA STREQUAL "ON")
    message(FATAL_ERROR "BUBBLESIM_CUDA=ON but no CUDA compiler (nvcc) was found. "
                        "Install the CUDA Toolkit or configure with -DBUBBLESIM_CUDA=OFF.")
  else()
    message(STATUS "bubblesim: nvcc not found, building the CPU-only configuration")
  endif()
endif()
message(STATUS "bubblesim: CUDA backend ${BUBBLESIM_HAVE_CUDA}")

find_package(nlohmann_json 3.10 REQUIRED)
if(NOT BUBBLESIM_FUZZ)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(CLI11 REQUIRED)
endif()
# OpenVDB (with TBB) also for the fuzz build: the `info` target reads files through it.
find_package(TBB REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

# Warning flags shared by every target of ours.
add_library(bubblesim_warnings INTERFACE)
target_compile_options(bubblesim_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU>>:-Wshadow=local>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:Clang>>:-Wshadow-uncaptured-local>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${BUBBLESIM_WERROR}>>:-Werror>
  # GCC 12 reports false -Warray-bounds inside nlohmann::json's std::map when JSON_DIAGNOSTICS
  # is on (GCC bug 106199 family); the code it points at is the library's, not ours.
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU>>:-Wno-array-bounds>)

if(BUBBLESIM_FUZZ)
  add_subdirectory(tests/fuzz)  # adds core/ itself, instrumented
  return()
endif()

add_subdirectory(core)
add_subdirectory(cpu)

if(BUBBLESIM_HAVE_CUDA)
  add_subdirectory(cuda)
endif()
add_subdirectory(apps/pipeline)
add_subdirectory(apps/bubblesim)

if(BUBBLESIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(tools)  # the study tools; the benchmarks only with BUBBLESIM_BENCH
