# The viewer and glTF checks that need node (web/node_modules from web/package-lock.json) and
# Debian's chromium, all on one remesh of data/spot.obj (default octa n = 128, effort 0, no
# metrics): a CTest fixture makes it once into build/test-artifacts/spot, then
#   gltf.spot_remesh  the Khronos glTF validator on its remesh.glb: 0 errors, 0 warnings;
#   browser.view      globe view of it, opened in headless chromium (view.test.mjs);
#   gltf.spot_lod_glb the validator on `globe lod --format glb` levels of it (n = 128, 8, 1).
# Both report "skipped" (exit 77) when node packages or chromium are missing.
find_program(GLOBE_NODE node)
set(_artifacts ${CMAKE_BINARY_DIR}/test-artifacts)
set(_web ${CMAKE_SOURCE_DIR}/web)
add_test(NAME render.spot_remesh
  COMMAND $<TARGET_FILE:globe_cli> remesh ${CMAKE_SOURCE_DIR}/data/spot.obj --effort 0
    --no-metrics --quiet -o ${_artifacts}/spot)
set_tests_properties(render.spot_remesh PROPERTIES FIXTURES_SETUP spot_remesh LABELS "browser;gltf"
  TIMEOUT 120)
if(GLOBE_NODE)
  add_test(NAME gltf.spot_remesh
    COMMAND ${GLOBE_NODE} ${_web}/validate-gltf.mjs ${_artifacts}/spot/remesh.glb)
  set_tests_properties(gltf.spot_remesh PROPERTIES FIXTURES_REQUIRED spot_remesh LABELS gltf
    TIMEOUT 60 SKIP_RETURN_CODE 77)
  add_test(NAME render.spot_lod_glb
    COMMAND $<TARGET_FILE:globe_cli> lod ${_artifacts}/spot -o ${_artifacts}/spot-lod --format glb
      --quiet)
  set_tests_properties(render.spot_lod_glb PROPERTIES FIXTURES_REQUIRED spot_remesh
    FIXTURES_SETUP spot_lod_glb LABELS gltf TIMEOUT 60)
  add_test(NAME gltf.spot_lod_glb
    COMMAND ${GLOBE_NODE} ${_web}/validate-gltf.mjs ${_artifacts}/spot-lod/n128/remesh.glb
      ${_artifacts}/spot-lod/n8/remesh.glb ${_artifacts}/spot-lod/n1/remesh.glb)
  set_tests_properties(gltf.spot_lod_glb PROPERTIES FIXTURES_REQUIRED spot_lod_glb LABELS gltf
    TIMEOUT 60 SKIP_RETURN_CODE 77)
  add_test(NAME browser.view
    COMMAND ${GLOBE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view.test.mjs --globe $<TARGET_FILE:globe_cli>
      --dir ${_artifacts}/spot --artifacts ${_artifacts}/browser --web ${_web})
  set_tests_properties(browser.view PROPERTIES FIXTURES_REQUIRED spot_remesh LABELS browser
    TIMEOUT 90 SKIP_RETURN_CODE 77)
else()
  message(WARNING "node not found: the browser and glTF validator tests are not registered "
    "(apt-get install nodejs npm; scripts/setup does)")
endif()
