cmake_minimum_required(VERSION 3.25)
project(saviour VERSION 0.1.0 LANGUAGES C CXX)

# All build options live here.
option(SAVIOUR_BUILD_TESTS "Build the unit and integration tests" ON)
option(SAVIOUR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SAVIOUR_WERROR "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Every executable lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(components/cmake/saviour.cmake)

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
# OpenCV (simulator camera I/O, victim detection): Debian's per-module -dev packages ship no
# CMake config (only the full libopencv-dev does), so the modules are found one by one.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(saviour_opencv INTERFACE)
target_include_directories(saviour_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
foreach(module objdetect imgcodecs imgproc core)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  target_link_libraries(saviour_opencv INTERFACE ${OPENCV_${module}_LIBRARY})
endforeach()
find_path(OPENCV_HAARCASCADES_DIR haarcascade_frontalface_default.xml
          PATHS /usr/share/opencv4/haarcascades /usr/share/opencv/haarcascades)
if(SAVIOUR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(SAVIOUR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(components/dds/codegen)
add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(comstation)
if(SAVIOUR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
