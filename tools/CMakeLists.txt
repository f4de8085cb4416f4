# Developer tools (not installed). Enable with add_subdirectory(tools) in the root CMakeLists.
add_executable(make_large_mesh make_large_mesh.cpp)
set_target_properties(make_large_mesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(make_large_mesh PRIVATE globe_mesh globe_warnings)
