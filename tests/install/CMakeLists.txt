# The installed package works on its own (install_test.sh): install the built tree, move the
# prefix, check nothing refers to the trees, build examples/ and a pkg-config program against it,
# run them and the installed CLI from elsewhere. Reuses the built tree (no rebuild of globe).
add_test(NAME install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR} ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} ${CMAKE_GENERATOR}
    "${CMAKE_BUILD_TYPE}" "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 300)
