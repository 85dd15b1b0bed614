cmake_minimum_required(VERSION 3.20)
project(skelgraph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKELGRAPH_BUILD_BENCH "Build benchmarks" OFF)
option(SKELGRAPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SKELGRAPH_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
# The core library needs Eigen, nanoflann and Qhull only; each part below adds its own
# dependencies and can be left out.
option(SKELGRAPH_BUILD_FORMATS
  "Build the graph, parameter and report files, skelgraph::formats (nlohmann_json, yaml-cpp)" ON)
option(SKELGRAPH_BUILD_IO "Build the map loaders, skelgraph::io (PCL io, OctoMap)" ON)
include(CMakeDependentOption)
# The viewer reads graph files.
cmake_dependent_option(SKELGRAPH_BUILD_VIEWER
  "Build the viewer and renderer (libpng, three.js in viewer/)" ON "SKELGRAPH_BUILD_FORMATS" OFF)
# The CLI reads and writes graph files, loads maps and has the view/render commands, so it
# needs all three parts; so do the tests.
cmake_dependent_option(SKELGRAPH_BUILD_CLI "Build the skelgraph command-line tool" ON
  "SKELGRAPH_BUILD_FORMATS;SKELGRAPH_BUILD_IO;SKELGRAPH_BUILD_VIEWER" OFF)

# Python bindings (python/): Debian's pybind11 on the system Python. Looking Python up first
# (quietly) keeps pybind11's own required lookup from failing the configure without it. The
# module loads maps (skelgraph::io), so without the IO part it is off and nothing is looked up.
if(SKELGRAPH_BUILD_IO)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the bindings")
  endif()
  find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
endif()
cmake_dependent_option(SKELGRAPH_BUILD_PYTHON
  "Build the Python module (default: on where pybind11 is found)" "${pybind11_FOUND}"
  "SKELGRAPH_BUILD_IO;SKELGRAPH_BUILD_FORMATS" OFF)

cmake_dependent_option(SKELGRAPH_BUILD_TESTS "Build the GoogleTest suite" ON
  "SKELGRAPH_BUILD_FORMATS" OFF)

include(cmake/CompilerOptions.cmake)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(Qhull REQUIRED)
if(SKELGRAPH_BUILD_FORMATS OR SKELGRAPH_BUILD_IO)
  # The formats' files, and the index of a map cut into tiles (skelgraph_io).
  find_package(nlohmann_json 3 REQUIRED)
endif()
if(SKELGRAPH_BUILD_FORMATS)
  find_package(yaml-cpp REQUIRED)
endif()
if(SKELGRAPH_BUILD_IO)
  # PCL's io module only, and only for the map loaders (target skelgraph_io). Debian's PCL
  # config drags in VTK, whose exported targets name MPI::MPI_C; looking MPI up first (C
  # language enabled above) satisfies that without linking VTK or MPI into anything.
  find_package(MPI QUIET COMPONENTS C)
  find_package(PCL 1.10 REQUIRED COMPONENTS common io)
  # OctoMap .bt/.ot files, read in skelgraph_io only (Debian: liboctomap-dev).
  find_package(octomap REQUIRED)
endif()

# ---- core library: no PCL, no printing ----
file(GLOB SKELGRAPH_CORE_SOURCES CONFIGURE_DEPENDS
  src/map/*.cpp src/skeleton/*.cpp src/graph/*.cpp src/corridors/*.cpp src/plan/*.cpp
  src/scenes/*.cpp src/params/*.cpp src/core/*.cpp src/tiles/*.cpp src/online/*.cpp)
add_library(skelgraph ${SKELGRAPH_CORE_SOURCES})
add_library(skelgraph::skelgraph ALIAS skelgraph)
target_include_directories(skelgraph PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(skelgraph PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skelgraph PUBLIC Eigen3::Eigen
  PRIVATE nanoflann::nanoflann Qhull::qhull_r)
target_compile_definitions(skelgraph PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph)
set_target_properties(skelgraph PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- graph, parameter and report files (JSON, YAML, GraphML, PLY/OBJ line sets) ----
if(SKELGRAPH_BUILD_FORMATS)
  file(GLOB SKELGRAPH_FORMATS_SOURCES CONFIGURE_DEPENDS src/formats/*.cpp)
  add_library(skelgraph_formats ${SKELGRAPH_FORMATS_SOURCES})
  add_library(skelgraph::formats ALIAS skelgraph_formats)
  set_target_properties(skelgraph_formats PROPERTIES EXPORT_NAME formats
    POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(skelgraph_formats PUBLIC skelgraph
    PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
  target_include_directories(skelgraph_formats PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  skelgraph_set_warnings(skelgraph_formats)
endif()

# ---- map loaders (PCL io) ----
if(SKELGRAPH_BUILD_IO)
  file(GLOB SKELGRAPH_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
  add_library(skelgraph_io ${SKELGRAPH_IO_SOURCES})
  add_library(skelgraph::io ALIAS skelgraph_io)
  set_target_properties(skelgraph_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(skelgraph_io PUBLIC skelgraph PRIVATE pcl_io pcl_common
    ${OCTOMAP_LIBRARIES} nlohmann_json::nlohmann_json)
  target_include_directories(skelgraph_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_include_directories(skelgraph_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS}
    ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(skelgraph_io PRIVATE ${PCL_DEFINITIONS})
  skelgraph_set_warnings(skelgraph_io)
  set_target_properties(skelgraph_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# ---- viewer and renderer (skelgraph view / render): cmake/Viewer.cmake ----
if(SKELGRAPH_BUILD_VIEWER)
  include(cmake/Viewer.cmake)
endif()

# ---- command-line tool ----
if(SKELGRAPH_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  file(GLOB SKELGRAPH_CLI_SOURCES CONFIGURE_DEPENDS apps/skelgraph/*.cpp)
  list(FILTER SKELGRAPH_CLI_SOURCES EXCLUDE REGEX "/(render|view)_[^/]*\\.cpp$")  # the viewer's
  add_executable(skelgraph_cli ${SKELGRAPH_CLI_SOURCES})
  set_target_properties(skelgraph_cli PROPERTIES OUTPUT_NAME skelgraph EXPORT_NAME cli)
  target_link_libraries(skelgraph_cli PRIVATE skelgraph skelgraph_formats skelgraph_io
    skelgraph_viewer CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(skelgraph_cli PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
  skelgraph_set_warnings(skelgraph_cli)
endif()
message(STATUS "skelgraph: formats ${SKELGRAPH_BUILD_FORMATS}, IO ${SKELGRAPH_BUILD_IO}, viewer ${SKELGRAPH_BUILD_VIEWER}, "
  "CLI ${SKELGRAPH_BUILD_CLI}, Python ${SKELGRAPH_BUILD_PYTHON}")

# ---- cmake --install: headers, libraries, CLI, skelgraphConfig.cmake ----
include(cmake/Install.cmake)

if(SKELGRAPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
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
# The ROS1 node (ros/): built where Debian's roscpp, message headers and generators are found.
cmake_dependent_option(SKELGRAPH_BUILD_ROS "Build the ROS node in ros/ where ROS is installed" ON
  "SKELGRAPH_BUILD_IO;SKELGRAPH_BUILD_FORMATS" OFF)
if(SKELGRAPH_BUILD_ROS)
  include(ros/cmake/RosDependencies.cmake)
endif()
if(SKELGRAPH_BUILD_ROS AND SKELGRAPH_ROS_FOUND)
  message(STATUS "ROS node: building skelgraph_node (ros/)")
  add_subdirectory(ros)
elseif(SKELGRAPH_BUILD_ROS)
  message(STATUS "ROS node: not built, missing ${SKELGRAPH_ROS_MISSING}")
else()
  message(STATUS "ROS node: not built (SKELGRAPH_BUILD_ROS is OFF)")
endif()
