# The Python module `globe`: a pybind11 extension (globe._core) over the static stage libraries,
# assembled with the pure-Python package into ${CMAKE_BINARY_DIR}/python/globe so that
# `PYTHONPATH=build/python /usr/bin/python3 -c "import globe"` works without installing, and
# installed as the `python` component (scripts/install-python: the user site of Debian's python3).

# pybind11 2.10 (Debian 12) locates Python through FindPython when asked; Debian's own interpreter
# is the one with numpy, so it is preferred over whatever `python3` comes first on PATH (pyenv).
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
endif()
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(FATAL_ERROR "the Python module needs pybind11 and the Python headers: install them with "
    "`sudo apt-get install pybind11-dev python3-dev python3-numpy` (or run scripts/setup), or "
    "configure with -DGLOBE_BUILD_PYTHON=OFF")
endif()

set(GLOBE_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/globe)
file(GLOB GLOBE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimization of the binding (it calls the libraries a few times per
# job; LTO would only lengthen the build); symbols stay hidden as pybind11 recommends.
pybind11_add_module(globe_python MODULE NO_EXTRAS ${GLOBE_PYTHON_SOURCES})
set_target_properties(globe_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${GLOBE_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(globe_python PRIVATE globe::globe globe_warnings nlohmann_json::nlohmann_json)

# The pure-Python part (every file of python/globe, so that new submodules need no edit here) is
# copied next to the extension at build time.
file(GLOB GLOBE_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/globe/*)
set(copied)
foreach(file ${GLOBE_PYTHON_FILES})
  get_filename_component(name ${file} NAME)
  if(name STREQUAL "__pycache__")
    continue()
  endif()
  add_custom_command(OUTPUT ${GLOBE_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${GLOBE_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${file} VERBATIM)
  list(APPEND copied ${GLOBE_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(globe_python_files ALL DEPENDS ${copied})
add_dependencies(globe_python globe_python_files)

# Install: relative destinations go under CMAKE_INSTALL_PREFIX (Debian's python3 reads
# /usr/local/lib/python3.X/dist-packages); scripts/install-python passes the user site instead.
set(GLOBE_PYTHON_INSTALL_DIR
  "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
  CACHE STRING "Directory the `globe` package is installed into (the python component)")
install(TARGETS globe_python LIBRARY DESTINATION ${GLOBE_PYTHON_INSTALL_DIR}/globe
  COMPONENT python)
install(FILES ${copied} DESTINATION ${GLOBE_PYTHON_INSTALL_DIR}/globe COMPONENT python)

# The pytest suite (tests/python) runs against the build tree's package; it also runs the CLI to
# check that Python and `globe` agree byte for byte.
if(GLOBE_BUILD_TESTS)
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GLOBE_CLI=$<TARGET_FILE:globe_cli>;GLOBE_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()

# globe batch (python/globe/batch*.py) on Dask: its cluster runs are their own tests (label
# batch; `long` for every shared model), so that the `python` suite above skips them.
if(GLOBE_BUILD_TESTS)
  set(GLOBE_BATCH_TEST_ENV
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GLOBE_CLI=$<TARGET_FILE:globe_cli>;GLOBE_SOURCE_DIR=${CMAKE_SOURCE_DIR};GLOBE_BATCH_TESTS=1")
  add_test(NAME python_batch COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_SOURCE_DIR}/tests/python/test_batch.py ${CMAKE_SOURCE_DIR}/tests/python/test_batch_faults.py)
  set_tests_properties(python_batch PROPERTIES LABELS batch TIMEOUT 900
    ENVIRONMENT "${GLOBE_BATCH_TEST_ENV}")
  add_test(NAME python_batch_every_model COMMAND ${Python_EXECUTABLE} -m pytest -q
    -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python/test_batch.py -k every_shared_model)
  set_tests_properties(python_batch_every_model PROPERTIES LABELS "batch;long" TIMEOUT 3600
    ENVIRONMENT "${GLOBE_BATCH_TEST_ENV};GLOBE_LONG_TESTS=1")
endif()
