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

# One header-plus-library dependency as the imported target globe::<name>:
#   globe_import_library(<name> <VAR> <header> <library> <debian-package> [<path-suffix>])
# finds <header> (below <path-suffix> too) into GLOBE_<VAR>_INCLUDE_DIR and <library> into
# GLOBE_<VAR>_LIBRARY, or records both as missing. A macro, so that the missing lists grow in the
# including scope.
macro(globe_import_library name var header library package)
  find_path(GLOBE_${var}_INCLUDE_DIR ${header} PATH_SUFFIXES ${ARGN})
  find_library(GLOBE_${var}_LIBRARY NAMES ${library})
  if(GLOBE_${var}_INCLUDE_DIR AND GLOBE_${var}_LIBRARY)
    if(NOT TARGET globe::${name})
      add_library(globe::${name} UNKNOWN IMPORTED)
      set_target_properties(globe::${name} PROPERTIES
        IMPORTED_LOCATION "${GLOBE_${var}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${GLOBE_${var}_INCLUDE_DIR}")
    endif()
  else()
    list(APPEND GLOBE_MISSING_LINK_LIBRARIES ${name})
    list(APPEND GLOBE_MISSING_LINK_PACKAGES ${package})
  endif()
endmacro()

globe_import_library(tinyexr TINYEXR tinyexr.h tinyexr libtinyexr-dev)
# stb_image_write's implementation (the PNG writer of the remesh stage) is in Debian's libstb.
globe_import_library(stb STB stb_image_write.h stb libstb-dev stb)
# tinygltf (the mesh stage's .glb writer): Debian ships it as a shared library (libtinygltf-dev).
globe_import_library(tinygltf TINYGLTF tiny_gltf.h tinygltf libtinygltf-dev)
