# Plan replay, rsc-view: one self-contained HTML file (three.js inlined) and
# PNG key frames (rsc/render/render.h). The page's script is
# viewer/src/viewer.js bundled with three.js (npm, pinned by
# viewer/package-lock.json, installed by tools/scripts/install-deps.sh) into one
# minified file by esbuild; rsc-view reads it when it writes a page.
set(RSC_VIEWER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(RSC_VIEWER_JS ${CMAKE_BINARY_DIR}/tools/rsc-viewer.js)
add_custom_command(OUTPUT ${RSC_VIEWER_JS}
  COMMAND ${CMAKE_COMMAND} -DVIEWER_DIR=${RSC_VIEWER_DIR} -DOUT=${RSC_VIEWER_JS}
          -P ${RSC_VIEWER_DIR}/bundle.cmake
  DEPENDS ${RSC_VIEWER_DIR}/src/viewer.js ${RSC_VIEWER_DIR}/package-lock.json
          ${RSC_VIEWER_DIR}/bundle.cmake
  COMMENT "Bundling the rsc-view page script (three.js + tools/view/viewer/src/viewer.js)"
  VERBATIM)
add_custom_target(rsc-viewer-js ALL DEPENDS ${RSC_VIEWER_JS})

add_library(rsc_view STATIC src/view.cpp)
add_library(rsc::view ALIAS rsc_view)
target_include_directories(rsc_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rsc_view PUBLIC rsc::geometry rsc::plan PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(rsc_view PRIVATE RSC_VIEWER_JS_DEFAULT="${RSC_VIEWER_JS}")
add_dependencies(rsc_view rsc-viewer-js)

add_executable(rsc-view src/rsc_view.cpp)
target_link_libraries(rsc-view PRIVATE rsc::view CLI11::CLI11)
