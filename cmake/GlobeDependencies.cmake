# Every dependency comes from a Debian package; a missing one stops configuration and names it.
# The Debian package and the find_package arguments are kept for the installed globeConfig.cmake,
# which finds again those that the libraries link (cmake/GlobePackage.cmake).
macro(globe_require pkg apt)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "globe needs ${pkg}: install it with `sudo apt-get install ${apt}` (or run scripts/setup)")
  endif()
  set(GLOBE_REQUIRE_${pkg}_APT ${apt})
  set(GLOBE_REQUIRE_${pkg}_ARGS ${ARGN})
endmacro()

# What a user of the library needs too (globeConfig.cmake finds the same packages): Eigen is in
# the public headers, TBB and Threads are linked, nlohmann_json is kept public for reports.
globe_require(Eigen3 libeigen3-dev NO_MODULE)
globe_require(nlohmann_json nlohmann-json3-dev)
globe_require(TBB libtbb-dev)
globe_require(Threads libc6-dev)
# glTF 2.0 writing (morph.glb): Debian's tinygltf shared library.
globe_require(TinyGLTF libtinygltf-dev)
# The CLI only.
globe_require(CLI11 libcli11-dev)

# CHOLMOD (SuiteSparse): the supernodal Cholesky of the sphere optimizer's all-vertex Newton
# step; Eigen's simplicial LDLT was 44 % of a bunny parametrization. tinyexr and stb: the image
# writers. None has a CMake package on Debian 12; GlobeLinkLibraries finds them by file.
include(GlobeLinkLibraries)
if(GLOBE_MISSING_LINK_LIBRARIES)
  string(REPLACE ";" ", " missing "${GLOBE_MISSING_LINK_LIBRARIES}")
  string(REPLACE ";" " " packages "${GLOBE_MISSING_LINK_PACKAGES}")
  message(FATAL_ERROR "globe needs ${missing}: install it with `sudo apt-get install ${packages}` (or run scripts/setup)")
endif()

# Exported with the package (globe::thirdparty_public / globe::thirdparty_private): the stage
# libraries link them PUBLIC / PRIVATE, so a consumer gets the public ones' usage requirements
# and only the private ones' libraries (static libraries need their dependencies at link time).
add_library(globe_thirdparty_public INTERFACE)
target_link_libraries(globe_thirdparty_public INTERFACE nlohmann_json::nlohmann_json Threads::Threads TBB::tbb)
set_target_properties(globe_thirdparty_public PROPERTIES EXPORT_NAME thirdparty_public)

add_library(globe_thirdparty_private INTERFACE)
target_compile_definitions(globe_thirdparty_private INTERFACE _USE_MATH_DEFINES)
target_link_libraries(globe_thirdparty_private INTERFACE globe::cholmod globe::tinyexr globe::stb
  globe::tinygltf)
set_target_properties(globe_thirdparty_private PROPERTIES EXPORT_NAME thirdparty_private)
