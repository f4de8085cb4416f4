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
# The static stage libraries are also linked into the Python extension module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(GLOBE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GLOBE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GLOBE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(GLOBE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLOBE_BUILD_PYTHON "Build the Python module (pybind11-dev, python3-dev, python3-numpy)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GlobeDependencies)
include(GNUInstallDirs)

if(GLOBE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings as errors for our own code only (third-party headers are SYSTEM includes).
add_library(globe_warnings INTERFACE)
target_compile_options(globe_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror
  -Wno-error=deprecated-declarations)
# -fPIC alone lets GCC assume any global function may be interposed at run time, which blocks
# inlining across functions of one file; nothing interposes into these static libraries.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(globe_warnings INTERFACE -fno-semantic-interposition)
endif()

# ---- the library: one static library per pipeline stage (src/<stage>/*.cpp, globbed so a stage
# can grow without touching this file), linked in dependency order; globe::globe is all of them.
set(GLOBE_STAGES core mesh pm sphere domain gim metrics remesh render smooth morph compress)
set(GLOBE_DEPS_core)
set(GLOBE_DEPS_mesh core)
set(GLOBE_DEPS_pm mesh)
set(GLOBE_DEPS_sphere pm)
set(GLOBE_DEPS_domain sphere)
set(GLOBE_DEPS_gim domain)
set(GLOBE_DEPS_metrics mesh)
set(GLOBE_DEPS_remesh gim metrics)
set(GLOBE_DEPS_compress remesh)
set(GLOBE_DEPS_render remesh)
set(GLOBE_DEPS_smooth remesh)
set(GLOBE_DEPS_morph remesh render)
add_library(globe INTERFACE)
add_library(globe::globe ALIAS globe)
target_compile_features(globe INTERFACE cxx_std_20)
foreach(stage ${GLOBE_STAGES})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp)
  add_library(globe_${stage} STATIC ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/empty.cpp)
  target_include_directories(globe_${stage}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(globe_${stage} PUBLIC Eigen3::Eigen globe_thirdparty_public
    PRIVATE $<BUILD_INTERFACE:globe_warnings> globe_thirdparty_private)
  foreach(dep ${GLOBE_DEPS_${stage}})
    target_link_libraries(globe_${stage} PUBLIC globe_${dep})
  endforeach()
  target_compile_definitions(globe_${stage} PUBLIC GLOBE_VERSION="${PROJECT_VERSION}")
  set_target_properties(globe_${stage} PROPERTIES EXPORT_NAME ${stage})  # globe::<stage>
  target_link_libraries(globe INTERFACE globe_${stage})
endforeach()
# morph.glb (morph/morphable.h) is written through Debian's tinygltf shared library.
target_link_libraries(globe_morph PRIVATE TinyGLTF::TinyGLTF)

# The .gimz header checksum is zlib's CRC-32.
globe_require(ZLIB zlib1g-dev)
target_link_libraries(globe_compress PRIVATE ZLIB::ZLIB)
# The smooth stage's GLSL evaluator (shaders/*.glsl, embedded into globe_smooth).
add_subdirectory(shaders)

# `globe view` pages embed three.js, compiled into globe_render from the npm package that
# scripts/setup installs into web/node_modules (web/package-lock.json), so that an installed
# globe writes self-contained pages without node or a network. Without it globe view says how
# to get it; everything else builds and works.
set(GLOBE_THREE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/three" CACHE PATH
  "three.js npm package (build/three.module.min.js) embedded into globe view pages")
set(_three_module "${GLOBE_THREE_DIR}/build/three.module.min.js")
set(_orbit_controls "${GLOBE_THREE_DIR}/examples/jsm/controls/OrbitControls.js")
if(NOT EXISTS "${_three_module}" OR NOT EXISTS "${_orbit_controls}")
  message(WARNING "three.js not found in ${GLOBE_THREE_DIR}: `globe view` will be unavailable "
    "(run scripts/setup, or `npm ci` in web/, then re-run cmake)")
  set(_three_module "")
  set(_orbit_controls "")
endif()
set(_viewer_assets "${CMAKE_CURRENT_BINARY_DIR}/generated/render/viewer_assets.cpp")
add_custom_command(OUTPUT "${_viewer_assets}"
  COMMAND ${CMAKE_COMMAND} -DTHREE_MODULE=${_three_module} -DORBIT_CONTROLS=${_orbit_controls}
    -DPAGE=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.html -DOUT=${_viewer_assets}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
    ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.html ${_three_module} ${_orbit_controls}
  COMMENT "Embedding three.js and the viewer page")
target_sources(globe_render PRIVATE "${_viewer_assets}")
# One string literal per asset: far beyond ISO C++'s minimum that -Wpedantic warns about.
set_source_files_properties("${_viewer_assets}" PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

# The optimized domain maps (data/domain_maps/*.gdm, made by scripts/make-domain-maps) are
# compiled into globe_domain, so an installed or moved library never looks for a source tree.
# Regenerating a .gdm file re-embeds it at the next build.
file(GLOB GLOBE_DOMAIN_MAP_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/domain_maps/*.gdm)
set(GLOBE_EMBEDDED_MAPS ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_domain_maps.cpp)
add_custom_command(OUTPUT ${GLOBE_EMBEDDED_MAPS}
  COMMAND ${CMAKE_COMMAND} -DMAP_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/domain_maps
    -DOUTPUT=${GLOBE_EMBEDDED_MAPS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedDomainMaps.cmake
  DEPENDS ${GLOBE_DOMAIN_MAP_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedDomainMaps.cmake
  COMMENT "Embedding data/domain_maps/*.gdm into globe_domain" VERBATIM)
target_sources(globe_domain PRIVATE ${GLOBE_EMBEDDED_MAPS})
# Clang's -Wpedantic objects to literals beyond the 65536 characters ISO C++ guarantees.
set_source_files_properties(${GLOBE_EMBEDDED_MAPS} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

# ---- the command-line tool
file(GLOB GLOBE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/globe/*.cpp)
add_executable(globe_cli ${GLOBE_APP_SOURCES})
set_target_properties(globe_cli PROPERTIES OUTPUT_NAME globe RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(globe_cli PRIVATE globe::globe globe_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

# ---- examples: an outside project over find_package(globe), built here too so they cannot rot
# (tests/install builds them again against an installed prefix).
add_subdirectory(examples)

# ---- install: headers, the static libraries, the CLI, the CMake package and globe.pc. Every
# installed file is relocatable (tests/install moves the prefix and greps it for build paths).
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/globe TYPE INCLUDE)
set(GLOBE_INSTALL_TARGETS globe globe_thirdparty_public globe_thirdparty_private)
foreach(stage ${GLOBE_STAGES})
  list(APPEND GLOBE_INSTALL_TARGETS globe_${stage})
endforeach()
install(TARGETS ${GLOBE_INSTALL_TARGETS} EXPORT globeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS globe_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/data/spot.obj DESTINATION ${CMAKE_INSTALL_DATADIR}/globe)

# The CMake package and globe.pc are written once every stage has its link libraries (deferred
# to the end of this file), so that what a stage links is found by consumers too.
install(EXPORT globeTargets NAMESPACE globe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/globe)
include(GlobePackage)
cmake_language(DEFER CALL globe_write_package_files)

# Developer tools (tools/make_large_mesh: the 2M-face input of the large-mesh benchmark;
# tools/scale_spread: the efficiency of scaled and translated copies).
add_subdirectory(tools)

if(GLOBE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLOBE_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(GLOBE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GLOBE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
