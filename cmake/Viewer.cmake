# The viewer and renderer (target skelgraph_viewer, for the CLI's view and render commands).
# `view` inlines three.js into its HTML page: the version pinned in viewer/package-lock.json,
# installed into viewer/node_modules by `npm ci` (scripts/setup.sh runs it). Configuring
# never runs npm, so that a configure needs no network and changes nothing in the source tree.
# `render` writes PNG with libpng.
find_package(PNG REQUIRED)
set(SKELGRAPH_VIEWER_DIR ${PROJECT_SOURCE_DIR}/viewer)
set(SKELGRAPH_THREE_DIR ${SKELGRAPH_VIEWER_DIR}/node_modules/three)
if(NOT EXISTS ${SKELGRAPH_THREE_DIR}/package.json)
  message(FATAL_ERROR "skelgraph viewer: three.js is missing from ${SKELGRAPH_THREE_DIR}. "
    "Run `npm ci --prefix viewer` (Node.js and npm; scripts/setup.sh installs and runs them), "
    "or configure with -DSKELGRAPH_BUILD_VIEWER=OFF (which also turns the CLI off).")
endif()
file(GLOB SKELGRAPH_THREE_FILES ${SKELGRAPH_THREE_DIR}/build/three.core.min.js
  ${SKELGRAPH_THREE_DIR}/build/three.module.min.js)
set(SKELGRAPH_VIEWER_ASSETS ${PROJECT_BINARY_DIR}/generated/skelgraph_viewer_assets.hpp)
add_custom_command(OUTPUT ${SKELGRAPH_VIEWER_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DTHREE_DIR=${SKELGRAPH_THREE_DIR} -DVIEWER_DIR=${SKELGRAPH_VIEWER_DIR}
    -DOUT=${SKELGRAPH_VIEWER_ASSETS} -P ${SKELGRAPH_VIEWER_DIR}/embed_assets.cmake
  DEPENDS ${SKELGRAPH_VIEWER_DIR}/embed_assets.cmake ${SKELGRAPH_VIEWER_DIR}/view.html
    ${SKELGRAPH_VIEWER_DIR}/view.css ${SKELGRAPH_VIEWER_DIR}/view.js
    ${SKELGRAPH_VIEWER_DIR}/package-lock.json ${SKELGRAPH_THREE_DIR}/package.json
    ${SKELGRAPH_THREE_FILES}
  COMMENT "Inlining three.js and the viewer page into skelgraph_viewer_assets.hpp"
  VERBATIM)
file(GLOB SKELGRAPH_VIEWER_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/apps/skelgraph/render_*.cpp ${PROJECT_SOURCE_DIR}/apps/skelgraph/view_*.cpp)
add_library(skelgraph_viewer STATIC ${SKELGRAPH_VIEWER_SOURCES} ${SKELGRAPH_VIEWER_ASSETS})
target_include_directories(skelgraph_viewer PUBLIC ${PROJECT_SOURCE_DIR}/apps/skelgraph
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(skelgraph_viewer PUBLIC skelgraph skelgraph_formats PRIVATE PNG::PNG
  nlohmann_json::nlohmann_json)
target_compile_definitions(skelgraph_viewer PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph_viewer)
