cmake_minimum_required(VERSION 3.25)
project(globe VERSION 0.1.0 LANGUAGES CXX C)

# Release by default: the optimizer is the product, a Debug build is 20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLOBE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GLOBE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GLOBE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(GLOBE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GlobeDependencies)

if(GLOBE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings as errors for our own code only (third-party headers are SYSTEM includes).
add_library(globe_warnings INTERFACE)
target_compile_options(globe_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  -Wno-error=deprecated-declarations)

# ---- the library: one static library per pipeline stage (src/<stage>/*.cpp, globbed so a stage
# can grow without touching this file), linked in dependency order; globe::globe is all of them.
set(GLOBE_STAGES core mesh pm sphere domain gim metrics remesh compress)
set(GLOBE_DEPS_core)
set(GLOBE_DEPS_mesh core)
set(GLOBE_DEPS_pm mesh)
set(GLOBE_DEPS_sphere pm)
set(GLOBE_DEPS_domain sphere)
set(GLOBE_DEPS_gim domain)
set(GLOBE_DEPS_metrics mesh)
set(GLOBE_DEPS_remesh gim metrics)
set(GLOBE_DEPS_compress remesh)
add_library(globe INTERFACE)
add_library(globe::globe ALIAS globe)
foreach(stage ${GLOBE_STAGES})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp)
  add_library(globe_${stage} STATIC ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/empty.cpp)
  target_include_directories(globe_${stage} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(globe_${stage} PUBLIC Eigen3::Eigen globe_thirdparty_public
    PRIVATE globe_warnings globe_thirdparty_private)
  foreach(dep ${GLOBE_DEPS_${stage}})
    target_link_libraries(globe_${stage} PUBLIC globe_${dep})
  endforeach()
  target_compile_definitions(globe_${stage} PUBLIC GLOBE_VERSION="${PROJECT_VERSION}")
  target_link_libraries(globe INTERFACE globe_${stage})
endforeach()

# The .gimz header checksum is zlib's CRC-32.
find_package(ZLIB REQUIRED)
target_link_libraries(globe_compress PRIVATE ZLIB::ZLIB)

# The optimized domain maps are read from the source tree (the one file that needs its path, so
# that every other translation unit compiles to the same command line in any checkout).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/domain/domain_map.cpp PROPERTIES
  COMPILE_DEFINITIONS GLOBE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# ---- the command-line tool
file(GLOB GLOBE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/globe/*.cpp)
add_executable(globe_cli ${GLOBE_APP_SOURCES})
set_target_properties(globe_cli PROPERTIES OUTPUT_NAME globe RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(globe_cli PRIVATE globe::globe globe_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

# ---- examples (compiled so they cannot rot)
file(GLOB GLOBE_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
foreach(src ${GLOBE_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  set_target_properties(example_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  target_link_libraries(example_${name} PRIVATE globe::globe globe_warnings)
endforeach()

# Developer tools (tools/make_large_mesh: the 2M-face input of the large-mesh benchmark;
# tools/scale_spread: the efficiency of scaled and translated copies).
add_subdirectory(tools)

if(GLOBE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLOBE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GLOBE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
