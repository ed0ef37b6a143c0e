# Bundles tools/view/viewer/src/viewer.js with three.js into one minified script
# (cmake -DVIEWER_DIR=... -DOUT=... -P bundle.cmake; run by the rsc-viewer-js
# target). Without the npm packages it only warns: rsc-view then says what to
# install when it is asked for a page.
set(esbuild ${VIEWER_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${esbuild} OR NOT EXISTS ${VIEWER_DIR}/node_modules/three/package.json)
  message(WARNING "rsc-view: ${VIEWER_DIR}/node_modules is missing; run tools/scripts/install-deps.sh "
                  "(installs three.js and esbuild from npm), then rebuild")
  return()
endif()
execute_process(
  COMMAND ${esbuild} ${VIEWER_DIR}/src/viewer.js --bundle --minify --format=iife --target=es2020
          --log-level=warning --outfile=${OUT}.tmp
  WORKING_DIRECTORY ${VIEWER_DIR}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUT}.tmp)
  message(FATAL_ERROR "rsc-view: esbuild failed (${rc}) on ${VIEWER_DIR}/src/viewer.js")
endif()
file(RENAME ${OUT}.tmp ${OUT})
