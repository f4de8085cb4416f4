# The C++ examples, one program per examples/*.cpp. A project of its own over the installed
# package, as a user would write it:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/globe/prefix
#   cmake --build build-examples
# The globe build also adds this directory (globe::globe is then its own target), so the examples
# are compiled with every build and cannot rot; tests/install builds them against an installed
# prefix that has been moved.
cmake_minimum_required(VERSION 3.25)
project(globe_examples LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)  # parametrizing is slow at -O0
endif()
if(NOT TARGET globe::globe)
  find_package(globe 0.1 REQUIRED)
endif()
# render_sphere_param writes its PNGs with stb_image_write (header only here: the example defines
# the implementation itself).
find_path(GLOBE_EXAMPLES_STB_DIR stb/stb_image_write.h)
if(NOT GLOBE_EXAMPLES_STB_DIR)
  message(FATAL_ERROR "the examples need stb/stb_image_write.h: `sudo apt-get install libstb-dev`")
endif()

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE globe::globe)
  target_include_directories(example_${name} SYSTEM PRIVATE ${GLOBE_EXAMPLES_STB_DIR})
  if(TARGET globe_warnings)  # inside the globe build: its warnings-as-errors
    target_link_libraries(example_${name} PRIVATE globe_warnings)
    set_target_properties(example_${name} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
  else()
    target_compile_options(example_${name} PRIVATE -Wall -Wextra)
  endif()
endforeach()
