find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SKELGRAPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(skelgraph_tests ${SKELGRAPH_TEST_SOURCES})
target_link_libraries(skelgraph_tests PRIVATE skelgraph skelgraph_io GTest::gtest_main
  nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES})  # octomap: writes the .bt/.ot test maps
target_include_directories(skelgraph_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
# test_graph_formats.cpp reads our PLY and OBJ files back with PCL's readers.
target_link_libraries(skelgraph_tests PRIVATE pcl_io pcl_common)
target_include_directories(skelgraph_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(skelgraph_tests PRIVATE ${PCL_DEFINITIONS})
target_include_directories(skelgraph_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(skelgraph_tests PRIVATE
  SKELGRAPH_CLI="$<TARGET_FILE:skelgraph_cli>"
  SKELGRAPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SKELGRAPH_SHARED_MAPS="${PROJECT_SOURCE_DIR}/../shared/maps")
add_dependencies(skelgraph_tests skelgraph_cli)
gtest_discover_tests(skelgraph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
