# The ROS1 node (skelgraph_node): a thin adapter that builds with the library's map pipeline
# and plans with its GraphPlanner. Added by the top-level CMakeLists.txt where
# cmake/RosDependencies.cmake finds Debian's ROS packages.
#
# The build folder's ros/ is the ROS package "skelgraph" (package.xml, launch/, rviz/ and the
# node's binary), so that with ROS_PACKAGE_PATH=<build>/ros `rosrun skelgraph skelgraph_node`
# and `roslaunch skelgraph skelgraph.launch` find it without a catkin workspace.

skelgraph_generate_messages(TARGET skelgraph_ros_msgs PACKAGE skelgraph
  CPP_NAMESPACE skelgraph_msgs
  MESSAGES msg/SkeletonVertex.msg msg/SkeletonEdge.msg msg/BuildStats.msg msg/SkeletonGraph.msg)

# Two standards (see src/built_graph.hpp): the calls into the build pipeline and the planner
# are C++20 like the library, the ROS side is C++17, as Debian's ROS message headers need.
add_library(skelgraph_node_library STATIC src/built_graph.cpp)
target_link_libraries(skelgraph_node_library PUBLIC skelgraph skelgraph_formats
  PRIVATE skelgraph_io)
skelgraph_set_warnings(skelgraph_node_library)

file(GLOB SKELGRAPH_NODE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(REMOVE_ITEM SKELGRAPH_NODE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/built_graph.cpp)
add_executable(skelgraph_node ${SKELGRAPH_NODE_SOURCES})
target_link_libraries(skelgraph_node PRIVATE skelgraph_node_library skelgraph_ros_msgs
  PkgConfig::SKELGRAPH_ROSCPP)
set_target_properties(skelgraph_node PROPERTIES CXX_STANDARD 17
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
skelgraph_set_warnings(skelgraph_node)

foreach(file package.xml launch/skelgraph.launch launch/skelgraph_headless.launch
    rviz/skelgraph.rviz)
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# Tests against a real rosmaster and the real node (rospy clients): only where the master
# and rospy are installed, and not in the sanitizer build, of which scripts/test.sh builds
# only the CLI and the gtest suite.
if(SKELGRAPH_BUILD_TESTS AND SKELGRAPH_SANITIZE)
  message(STATUS "ROS node tests: not registered in the sanitizer build")
elseif(SKELGRAPH_BUILD_TESTS)
  # The build queue needs no master: a plain gtest.
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(skelgraph_ros_unit_tests test/test_build_queue.cpp src/build_queue.cpp)
  target_link_libraries(skelgraph_ros_unit_tests PRIVATE skelgraph GTest::gtest_main)
  set_target_properties(skelgraph_ros_unit_tests PROPERTIES CXX_STANDARD 17)
  skelgraph_set_warnings(skelgraph_ros_unit_tests)
  gtest_discover_tests(skelgraph_ros_unit_tests DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 60 LABELS ros)

  find_program(SKELGRAPH_ROSMASTER rosmaster)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import rospy, sensor_msgs.msg, nav_msgs.srv"
    RESULT_VARIABLE SKELGRAPH_ROSPY_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(SKELGRAPH_ROSMASTER AND NOT SKELGRAPH_ROSPY_MISSING)
    foreach(test node launch online)
      add_test(NAME ros_${test}
        COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_${test}.py
          --node $<TARGET_FILE:skelgraph_node> --cli $<TARGET_FILE:skelgraph_cli>
          --messages ${skelgraph_ros_msgs_PYTHON_DIR}
          --package-dir ${CMAKE_CURRENT_BINARY_DIR})
      # No __pycache__ in the source tree from importing ros_harness.
      set_tests_properties(ros_${test} PROPERTIES TIMEOUT 120 LABELS ros
        ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
    endforeach()
  else()
    message(STATUS "ROS node tests: not registered (need rosmaster and python3-rospy)")
  endif()
endif()
