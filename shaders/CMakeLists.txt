# The GLSL sources of the smooth stage are shipped here and embedded into globe_smooth (as raw
# string literals, smooth/glsl.h), so the library and its users compile the very files in this
# folder. Editing a shader re-runs the configure step.
set(GLOBE_SHADER_FILES smooth_surface.glsl smooth_evaluate.frag smooth_surface.vert fullscreen.vert)
set(body "// Generated from shaders/ by shaders/CMakeLists.txt; do not edit.\n#include \"globe/smooth/glsl.h\"\nnamespace globe::glsl_sources {\n")
foreach(f ${GLOBE_SHADER_FILES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/${f} text)
  string(MAKE_C_IDENTIFIER ${f} id)
  string(APPEND body "extern const char* const ${id};\nconst char* const ${id} = R\"glsl_src(${text})glsl_src\";\n")
endforeach()
string(APPEND body "}  // namespace globe::glsl_sources\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/smooth_glsl_sources.cpp CONTENT "${body}" @ONLY)
target_sources(globe_smooth PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/smooth_glsl_sources.cpp)
