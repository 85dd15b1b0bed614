cmake_minimum_required(VERSION 3.20)
project(skelgraph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKELGRAPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SKELGRAPH_BUILD_BENCH "Build benchmarks" OFF)
option(SKELGRAPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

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

# ---- core library: no PCL, no printing ----
file(GLOB SKELGRAPH_CORE_SOURCES CONFIGURE_DEPENDS
  src/map/*.cpp src/skeleton/*.cpp src/graph/*.cpp src/plan/*.cpp src/scenes/*.cpp
  src/params/*.cpp)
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
target_link_libraries(skelgraph_io PUBLIC skelgraph PRIVATE pcl_io pcl_common)
target_include_directories(skelgraph_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(skelgraph_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(skelgraph_io PRIVATE ${PCL_DEFINITIONS})
skelgraph_set_warnings(skelgraph_io)
set_target_properties(skelgraph_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- command-line tool ----
file(GLOB SKELGRAPH_CLI_SOURCES CONFIGURE_DEPENDS apps/skelgraph/*.cpp)
add_executable(skelgraph_cli ${SKELGRAPH_CLI_SOURCES})
set_target_properties(skelgraph_cli PROPERTIES OUTPUT_NAME skelgraph)
target_link_libraries(skelgraph_cli PRIVATE skelgraph skelgraph_io CLI11::CLI11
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
endif()
if(SKELGRAPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
