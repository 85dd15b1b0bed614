find_package(GTest REQUIRED)
include(GoogleTest)

# The core library's tests always; those of the map loaders, the CLI and the viewer only
# when those parts are built (each list names the files that need the part).
set(SKELGRAPH_IO_TESTS test_fuzz_regressions.cpp test_graph_formats.cpp test_io.cpp
  test_map_loaders.cpp test_tile_store.cpp)
set(SKELGRAPH_CLI_TESTS test_bad_input.cpp test_cli.cpp test_map_setup.cpp test_real_maps.cpp
  test_render.cpp test_viewer.cpp)
file(GLOB SKELGRAPH_TEST_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM SKELGRAPH_TEST_SOURCES ${SKELGRAPH_IO_TESTS} ${SKELGRAPH_CLI_TESTS})
if(SKELGRAPH_BUILD_IO)
  list(APPEND SKELGRAPH_TEST_SOURCES ${SKELGRAPH_IO_TESTS})
endif()
if(SKELGRAPH_BUILD_CLI)  # the CLI implies the IO part and the viewer
  list(APPEND SKELGRAPH_TEST_SOURCES ${SKELGRAPH_CLI_TESTS})
endif()

add_executable(skelgraph_tests ${SKELGRAPH_TEST_SOURCES})
target_link_libraries(skelgraph_tests PRIVATE skelgraph skelgraph_formats GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_include_directories(skelgraph_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(skelgraph_tests PRIVATE
  SKELGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SKELGRAPH_SHARED_MAPS="${PROJECT_SOURCE_DIR}/../shared/maps")
if(SKELGRAPH_BUILD_IO)
  # octomap: writes the .bt/.ot test maps; test_graph_formats.cpp reads our PLY and OBJ
  # files back with PCL's readers.
  target_link_libraries(skelgraph_tests PRIVATE skelgraph_io ${OCTOMAP_LIBRARIES} pcl_io
    pcl_common)
  target_include_directories(skelgraph_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS}
    ${OCTOMAP_INCLUDE_DIRS})
  target_compile_definitions(skelgraph_tests PRIVATE ${PCL_DEFINITIONS})
endif()
if(SKELGRAPH_BUILD_CLI)
  # test_render.cpp and test_viewer.cpp call the renderer and decode PNG.
  target_link_libraries(skelgraph_tests PRIVATE skelgraph_viewer PNG::PNG)
  target_compile_definitions(skelgraph_tests PRIVATE SKELGRAPH_CLI="$<TARGET_FILE:skelgraph_cli>")
  add_dependencies(skelgraph_tests skelgraph_cli)
endif()
gtest_discover_tests(skelgraph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

include(${CMAKE_CURRENT_SOURCE_DIR}/package_tests.cmake)
