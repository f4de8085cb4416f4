# One GoogleTest executable per stage folder (tests/<stage>/*.cpp), all registered with CTest.
# tests/support/ holds fixtures shared by every suite.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB GLOBE_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(globe_test_support STATIC ${GLOBE_TEST_SUPPORT})
target_include_directories(globe_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(globe_test_support PUBLIC globe_core GTest::gtest nlohmann_json::nlohmann_json
  PRIVATE globe_warnings)
# Paths are private to fixtures.cpp so that the other test files compile alike in any checkout.
target_compile_definitions(globe_test_support PRIVATE
  GLOBE_SHARED_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/../../shared/models"
  GLOBE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data"
  GLOBE_CLI="$<TARGET_FILE:globe_cli>")

file(GLOB GLOBE_TEST_STAGES LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${GLOBE_TEST_STAGES})
  get_filename_component(stage ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR stage STREQUAL "support")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${stage} ${sources})
  target_link_libraries(test_${stage} PRIVATE globe_test_support GTest::gtest_main globe_warnings)
  # Stage suites link only their stage (and what it depends on), so a stage under construction
  # never breaks another stage's tests; suites named cli/robustness use the CLI binary.
  if(stage IN_LIST GLOBE_STAGES)
    target_link_libraries(test_${stage} PRIVATE globe_${stage})
  else()
    target_link_libraries(test_${stage} PRIVATE globe::globe)
    add_dependencies(test_${stage} globe_cli)
  endif()
  if(stage STREQUAL "robustness")
    target_compile_definitions(test_${stage} PRIVATE GLOBE_CLI="$<TARGET_FILE:globe_cli>"
      GLOBE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  elseif(stage STREQUAL "morph" OR stage STREQUAL "format_cli")
    # reads morph.glb / the --format glb files back with tinygltf
    target_link_libraries(test_${stage} PRIVATE TinyGLTF::TinyGLTF)
  elseif(stage STREQUAL "mesh")
    target_compile_definitions(test_${stage} PRIVATE GLOBE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
  # Suites named *_long also carry the label `long` (ctest -LE long leaves them out).
  set(labels ${stage})
  if(stage MATCHES "_long$")
    list(APPEND labels long)
  endif()
  gtest_discover_tests(test_${stage} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endforeach()

# The sphere suite's solve tests read CHOLMOD's factor (tests/sphere/test_newton_solve.cpp, which
# includes src/sphere/detail/newton_solve.h).
if(TARGET test_sphere AND TARGET globe::cholmod)
  target_link_libraries(test_sphere PRIVATE globe::cholmod)
  target_include_directories(test_sphere PRIVATE ${CMAKE_SOURCE_DIR}/src)
endif()

# Browser and glTF-validator tests (node + chromium; tests/browser/CMakeLists.txt).
add_subdirectory(browser)
# tests/install: the installed package works on its own (label install).
add_subdirectory(install)
