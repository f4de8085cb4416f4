# The libraries globe's static libraries link that ship no CMake package on Debian 12, as imported
# targets: globe::cholmod (CHOLMOD + SuiteSparse_config), globe::tinyexr, globe::stb. The build
# (cmake/GlobeDependencies.cmake) and the installed globeConfig.cmake both include this file, so a
# consumer of an installed globe finds the same libraries on its own machine, by name, and no
# absolute path of the machine that built globe is recorded in the package.
# Lists what is not found in GLOBE_MISSING_LINK_LIBRARIES and its Debian packages in
# GLOBE_MISSING_LINK_PACKAGES.
set(GLOBE_MISSING_LINK_LIBRARIES "")
set(GLOBE_MISSING_LINK_PACKAGES "")

find_path(GLOBE_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(GLOBE_CHOLMOD_LIBRARY NAMES cholmod)
find_library(GLOBE_SUITESPARSECONFIG_LIBRARY NAMES suitesparseconfig)
if(GLOBE_CHOLMOD_INCLUDE_DIR AND GLOBE_CHOLMOD_LIBRARY AND GLOBE_SUITESPARSECONFIG_LIBRARY)
  if(NOT TARGET globe::cholmod)
    add_library(globe::cholmod UNKNOWN IMPORTED)
    set_target_properties(globe::cholmod PROPERTIES
      IMPORTED_LOCATION "${GLOBE_CHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${GLOBE_CHOLMOD_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${GLOBE_SUITESPARSECONFIG_LIBRARY}")
  endif()
else()
  list(APPEND GLOBE_MISSING_LINK_LIBRARIES CHOLMOD)
  list(APPEND GLOBE_MISSING_LINK_PACKAGES libsuitesparse-dev)
endif()

find_path(GLOBE_TINYEXR_INCLUDE_DIR tinyexr.h)
find_library(GLOBE_TINYEXR_LIBRARY NAMES tinyexr)
if(GLOBE_TINYEXR_INCLUDE_DIR AND GLOBE_TINYEXR_LIBRARY)
  if(NOT TARGET globe::tinyexr)
    add_library(globe::tinyexr UNKNOWN IMPORTED)
    set_target_properties(globe::tinyexr PROPERTIES
      IMPORTED_LOCATION "${GLOBE_TINYEXR_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${GLOBE_TINYEXR_INCLUDE_DIR}")
  endif()
else()
  list(APPEND GLOBE_MISSING_LINK_LIBRARIES tinyexr)
  list(APPEND GLOBE_MISSING_LINK_PACKAGES libtinyexr-dev)
endif()

# stb_image_write's implementation (the PNG writer of the remesh stage) is in Debian's libstb.
find_path(GLOBE_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
find_library(GLOBE_STB_LIBRARY NAMES stb)
if(GLOBE_STB_INCLUDE_DIR AND GLOBE_STB_LIBRARY)
  if(NOT TARGET globe::stb)
    add_library(globe::stb UNKNOWN IMPORTED)
    set_target_properties(globe::stb PROPERTIES
      IMPORTED_LOCATION "${GLOBE_STB_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${GLOBE_STB_INCLUDE_DIR}")
  endif()
else()
  list(APPEND GLOBE_MISSING_LINK_LIBRARIES stb)
  list(APPEND GLOBE_MISSING_LINK_PACKAGES libstb-dev)
endif()

# tinygltf (the mesh stage's .glb writer): Debian ships it as a shared library (libtinygltf-dev).
find_path(GLOBE_TINYGLTF_INCLUDE_DIR tiny_gltf.h)
find_library(GLOBE_TINYGLTF_LIBRARY NAMES tinygltf)
if(GLOBE_TINYGLTF_INCLUDE_DIR AND GLOBE_TINYGLTF_LIBRARY)
  if(NOT TARGET globe::tinygltf)
    add_library(globe::tinygltf UNKNOWN IMPORTED)
    set_target_properties(globe::tinygltf PROPERTIES
      IMPORTED_LOCATION "${GLOBE_TINYGLTF_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${GLOBE_TINYGLTF_INCLUDE_DIR}")
  endif()
else()
  list(APPEND GLOBE_MISSING_LINK_LIBRARIES tinygltf)
  list(APPEND GLOBE_MISSING_LINK_PACKAGES libtinygltf-dev)
endif()
