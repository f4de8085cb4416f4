# libFuzzer targets, one per reader format (needs clang: CC=clang CXX=clang++; see scripts/ci-fuzz).
# Each target links only the mesh stage, built with the same fuzzer/sanitizer instrumentation.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GLOBE_BUILD_FUZZ needs clang (configure with CC=clang CXX=clang++)")
endif()
foreach(fmt obj off ply stl)
  add_executable(fuzz_read_${fmt} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_read.cpp)
  target_compile_definitions(fuzz_read_${fmt} PRIVATE GLOBE_FUZZ_FORMAT_${fmt})
  target_compile_options(fuzz_read_${fmt} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_read_${fmt} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_read_${fmt} PRIVATE globe_mesh globe_warnings)
  set_target_properties(fuzz_read_${fmt} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()

# The .gimz decoder (compress stage).
add_executable(fuzz_gimz ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_gimz.cpp)
target_compile_options(fuzz_gimz PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_gimz PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_gimz PRIVATE globe_compress globe_warnings)
set_target_properties(fuzz_gimz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

# Coverage feedback needs the code under test instrumented too (not only the entry point).
foreach(lib globe_core globe_mesh globe_compress)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
