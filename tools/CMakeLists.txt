# Developer tools (not installed): make_large_mesh (the 2M-face benchmark input), scale_spread.
add_executable(make_large_mesh make_large_mesh.cpp)
set_target_properties(make_large_mesh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(make_large_mesh PRIVATE globe_mesh globe_warnings)

# scale_spread MESH: the efficiency of eight scaled / translated copies (docs/robustness.md).
add_executable(scale_spread scale_spread.cpp)
set_target_properties(scale_spread PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(scale_spread PRIVATE globe_sphere globe_mesh globe_warnings)
