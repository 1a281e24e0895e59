cmake_minimum_required(VERSION 3.25)
project(SmaSelfSense VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMA_BUILD_TESTS "Build the test suite" ON)
option(SMA_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SMA_BUILD_GUI "Build the Qt parts (devices, widgets, GUI)" ON)
option(SMA_WERROR "Treat warnings in our own code as errors (the ci preset)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Source lists: each target globs its own folder (file(GLOB ... CONFIGURE_DEPENDS)), so
# every .cpp under a target's folder belongs to that target and adding a file needs no
# CMake edit; a file that must not be in it is removed by name in that folder's
# CMakeLists.txt (e.g. the firmware, the CLI commands that need Qt). Warnings come from
# the sma_warnings target, include roots from sma_include_root (cmake/SmaTargets.cmake).
include(cmake/SmaTargets.cmake)
include(cmake/SmaVersion.cmake)
include(GNUInstallDirs)

set(SMA_RESOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Math's students_t
find_package(CLI11 2.1 REQUIRED)
sma_system_includes(Eigen3::Eigen)

add_subdirectory(core)
if(SMA_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts SerialPort Test Svg)
  sma_system_includes(Qt6::Core Qt6::Gui Qt6::Widgets Qt6::Charts Qt6::SerialPort Qt6::Test Qt6::Svg)
  set(CMAKE_AUTOMOC ON)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/devices/CMakeLists.txt)
    add_subdirectory(devices)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/widgets/CMakeLists.txt)
    add_subdirectory(widgets)
  endif()
endif()
add_subdirectory(app)

if(SMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# cmake --install and cpack -G DEB (cmake/SmaInstall.cmake, docs in README "Install").
include(cmake/SmaInstall.cmake)

if(SMA_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
