# Google Benchmark programs, one per bench/*.cpp. Results are recorded in bench/RESULTS.md.
find_package(benchmark REQUIRED)
file(GLOB GLOBE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${GLOBE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(${name} PRIVATE globe::globe benchmark::benchmark globe_warnings)
  target_compile_definitions(${name} PRIVATE
    GLOBE_SHARED_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/../../shared/models"
    GLOBE_SOURCE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
endforeach()
