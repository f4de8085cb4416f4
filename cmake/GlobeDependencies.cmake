# Every dependency comes from a Debian package; a missing one stops configuration and names it.
macro(globe_require pkg apt)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "globe needs ${pkg}: install it with `sudo apt-get install ${apt}` (or run scripts/setup)")
  endif()
endmacro()

macro(globe_require_header var header apt)
  find_path(${var} ${header} PATHS /usr/include /usr/include/stb /usr/local/include)
  if(NOT ${var})
    message(FATAL_ERROR "globe needs ${header}: install it with `sudo apt-get install ${apt}` (or run scripts/setup)")
  endif()
endmacro()

globe_require(Eigen3 libeigen3-dev NO_MODULE)
globe_require(nlohmann_json nlohmann-json3-dev)
globe_require(CLI11 libcli11-dev)
globe_require(TBB libtbb-dev)
globe_require(Threads libc6-dev)
globe_require(TinyGLTF libtinygltf-dev)

# OpenMesh ships no CMake config on Debian; find headers and libraries directly.
find_path(OPENMESH_INCLUDE_DIR OpenMesh/Core/Mesh/TriMeshT.hh)
find_library(OPENMESH_CORE_LIBRARY NAMES OpenMeshCore)
find_library(OPENMESH_TOOLS_LIBRARY NAMES OpenMeshTools)
if(NOT OPENMESH_INCLUDE_DIR OR NOT OPENMESH_CORE_LIBRARY)
  message(FATAL_ERROR "globe needs OpenMesh: install it with `sudo apt-get install libopenmesh-dev` (or run scripts/setup)")
endif()

globe_require_header(STB_INCLUDE_DIR stb_image_write.h libstb-dev)
globe_require_header(TINYEXR_INCLUDE_DIR tinyexr.h libtinyexr-dev)
find_library(TINYEXR_LIBRARY NAMES tinyexr)
find_library(STB_LIBRARY NAMES stb)

# CHOLMOD (SuiteSparse): the supernodal Cholesky of the sphere optimizer's all-vertex Newton
# step; Eigen's simplicial LDLT was 44 % of a bunny parametrization. No CMake config on Debian 12.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(SUITESPARSECONFIG_LIBRARY NAMES suitesparseconfig)
if(NOT CHOLMOD_INCLUDE_DIR OR NOT CHOLMOD_LIBRARY OR NOT SUITESPARSECONFIG_LIBRARY)
  message(FATAL_ERROR "globe needs CHOLMOD: install it with `sudo apt-get install libsuitesparse-dev` (or run scripts/setup)")
endif()

add_library(globe_thirdparty_public INTERFACE)
target_link_libraries(globe_thirdparty_public INTERFACE nlohmann_json::nlohmann_json Threads::Threads TBB::tbb)

add_library(globe_thirdparty_private INTERFACE)
target_include_directories(globe_thirdparty_private SYSTEM INTERFACE ${OPENMESH_INCLUDE_DIR}
  ${STB_INCLUDE_DIR} ${TINYEXR_INCLUDE_DIR})
target_compile_definitions(globe_thirdparty_private INTERFACE _USE_MATH_DEFINES)
target_include_directories(globe_thirdparty_private SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(globe_thirdparty_private INTERFACE ${OPENMESH_CORE_LIBRARY}
  ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
if(OPENMESH_TOOLS_LIBRARY)
  target_link_libraries(globe_thirdparty_private INTERFACE ${OPENMESH_TOOLS_LIBRARY})
endif()
if(TINYEXR_LIBRARY)
  target_link_libraries(globe_thirdparty_private INTERFACE ${TINYEXR_LIBRARY})
endif()
if(STB_LIBRARY)
  target_link_libraries(globe_thirdparty_private INTERFACE ${STB_LIBRARY})
endif()
