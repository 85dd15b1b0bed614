cmake_minimum_required(VERSION 3.20)
project(skelgraph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKELGRAPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SKELGRAPH_BUILD_BENCH "Build benchmarks" OFF)
option(SKELGRAPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SKELGRAPH_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# Python bindings (python/): Debian's pybind11 on the system Python. Looking Python up first
# (quietly) keeps pybind11's own required lookup from failing the configure without it.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the bindings")
endif()
find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
option(SKELGRAPH_BUILD_PYTHON "Build the Python module (default: on where pybind11 is found)"
  ${pybind11_FOUND})

include(cmake/CompilerOptions.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(Qhull REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
# PCL's io module only, and only for the map loaders (target skelgraph_io). Debian's PCL
# config drags in VTK, whose exported targets name MPI::MPI_C; looking MPI up first (C
# language enabled above) satisfies that without linking VTK or MPI into anything.
find_package(MPI QUIET COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io)
# OctoMap .bt/.ot files, read in skelgraph_io only (Debian: liboctomap-dev).
find_package(octomap REQUIRED)

# ---- core library: no PCL, no printing ----
file(GLOB SKELGRAPH_CORE_SOURCES CONFIGURE_DEPENDS
  src/map/*.cpp src/skeleton/*.cpp src/graph/*.cpp src/plan/*.cpp src/scenes/*.cpp
  src/params/*.cpp src/core/*.cpp)
add_library(skelgraph ${SKELGRAPH_CORE_SOURCES})
add_library(skelgraph::skelgraph ALIAS skelgraph)
target_include_directories(skelgraph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(skelgraph PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skelgraph PUBLIC Eigen3::Eigen
  PRIVATE nanoflann::nanoflann Qhull::qhull_r nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(skelgraph PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph)
set_target_properties(skelgraph PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- map loaders (PCL io) ----
file(GLOB SKELGRAPH_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
add_library(skelgraph_io ${SKELGRAPH_IO_SOURCES})
add_library(skelgraph::io ALIAS skelgraph_io)
target_link_libraries(skelgraph_io PUBLIC skelgraph PRIVATE pcl_io pcl_common
  ${OCTOMAP_LIBRARIES})
target_include_directories(skelgraph_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(skelgraph_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(skelgraph_io PRIVATE ${PCL_DEFINITIONS})
skelgraph_set_warnings(skelgraph_io)
set_target_properties(skelgraph_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- viewer and renderer (skelgraph view / render) ----
# `view` inlines three.js into its HTML page: the version pinned in viewer/package-lock.json,
# installed into viewer/node_modules by `npm ci` (scripts/setup.sh runs it; configuring runs
# it too when npm is there and the package is missing). `render` writes PNG with libpng.
find_package(PNG REQUIRED)
set(SKELGRAPH_VIEWER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(SKELGRAPH_THREE_DIR ${SKELGRAPH_VIEWER_DIR}/node_modules/three)
if(NOT EXISTS ${SKELGRAPH_THREE_DIR}/package.json)
  find_program(SKELGRAPH_NPM npm)
  if(SKELGRAPH_NPM)
    message(STATUS "viewer: three.js missing, running npm ci in ${SKELGRAPH_VIEWER_DIR}")
    execute_process(COMMAND ${SKELGRAPH_NPM} ci --no-audit --no-fund
      WORKING_DIRECTORY ${SKELGRAPH_VIEWER_DIR} RESULT_VARIABLE SKELGRAPH_NPM_RESULT)
  endif()
  if(NOT EXISTS ${SKELGRAPH_THREE_DIR}/package.json)
    message(FATAL_ERROR "three.js is missing from ${SKELGRAPH_THREE_DIR}: run "
      "`npm ci --prefix viewer` (Node.js and npm; scripts/setup.sh installs and runs them)")
  endif()
endif()
file(GLOB SKELGRAPH_THREE_FILES ${SKELGRAPH_THREE_DIR}/build/three.core.min.js
  ${SKELGRAPH_THREE_DIR}/build/three.module.min.js)
set(SKELGRAPH_VIEWER_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/generated/skelgraph_viewer_assets.hpp)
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
  apps/skelgraph/render_*.cpp apps/skelgraph/view_*.cpp)
add_library(skelgraph_viewer STATIC ${SKELGRAPH_VIEWER_SOURCES} ${SKELGRAPH_VIEWER_ASSETS})
target_include_directories(skelgraph_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/apps/skelgraph
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(skelgraph_viewer PUBLIC skelgraph PRIVATE PNG::PNG
  nlohmann_json::nlohmann_json)
target_compile_definitions(skelgraph_viewer PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph_viewer)

# ---- command-line tool ----
file(GLOB SKELGRAPH_CLI_SOURCES CONFIGURE_DEPENDS apps/skelgraph/*.cpp)
list(FILTER SKELGRAPH_CLI_SOURCES EXCLUDE REGEX "/(render|view)_[^/]*\\.cpp$")  # skelgraph_viewer
add_executable(skelgraph_cli ${SKELGRAPH_CLI_SOURCES})
set_target_properties(skelgraph_cli PROPERTIES OUTPUT_NAME skelgraph)
target_link_libraries(skelgraph_cli PRIVATE skelgraph skelgraph_io skelgraph_viewer CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_definitions(skelgraph_cli PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph_cli)

install(TARGETS skelgraph skelgraph_io skelgraph_cli EXPORT skelgraphTargets
  ARCHIVE DESTINATION lib LIBRARY DESTINATION lib RUNTIME DESTINATION bin)
install(DIRECTORY include/skelgraph DESTINATION include)
install(EXPORT skelgraphTargets NAMESPACE skelgraph:: DESTINATION lib/cmake/skelgraph)

if(SKELGRAPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # tests/test_render.cpp and test_viewer.cpp call the renderer and decode PNG.
  target_link_libraries(skelgraph_tests PRIVATE skelgraph_viewer PNG::PNG)
endif()
if(SKELGRAPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SKELGRAPH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(SKELGRAPH_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
