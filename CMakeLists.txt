cmake_minimum_required(VERSION 3.25)
project(caustics VERSION 0.1.0 LANGUAGES C CXX)

# Real-time caustics: an offline baker (bake/), a baked package format (formats/), and a Vulkan
# ray-tracing runtime (runtime/ + shaders/). See docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(CAUSTICS_WERROR "Treat warnings as errors (on in CI)" OFF)
option(CAUSTICS_BUILD_TESTS "Build the test suite" ON)
option(CAUSTICS_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# Warnings live on one INTERFACE target that every first-party target links.
add_library(caustics_warnings INTERFACE)
target_compile_options(caustics_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${CAUSTICS_WERROR}>:-Werror>)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)

# The baker's scene IR (bake/include), shared by every bake/ sub-module.
add_library(caustics_bake_scene INTERFACE)
target_include_directories(caustics_bake_scene INTERFACE ${CMAKE_SOURCE_DIR}/bake/include)
target_link_libraries(caustics_bake_scene INTERFACE caustics_formats glm::glm)

if(CAUSTICS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # caustics_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary, its tests discovered.
  function(caustics_add_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main caustics_warnings)
    target_compile_definitions(${name} PRIVATE
      CAUSTICS_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CAUSTICS_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endfunction()
endif()

# Modules in dependency order (bake -> formats <- runtime). A developer working on one module can
# configure a subset, e.g. -DCAUSTICS_MODULES="formats;bake/import".
set(CAUSTICS_MODULES "formats;bake/import;bake/mesh;bake/visibility;bake/core;bake/cli;bake/export;bake/bench;scenes;runtime/image;runtime/metrics;runtime"
    CACHE STRING "Modules to build, in dependency order")
if(CAUSTICS_BUILD_TESTS)
  add_subdirectory(tests/shaders)  # header-only: shaders/shared compiled as C++
endif()
foreach(module IN LISTS CAUSTICS_MODULES)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
  if(CAUSTICS_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/${module}/CMakeLists.txt)
    add_subdirectory(tests/${module})
  endif()
endforeach()
