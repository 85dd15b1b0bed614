# Tests of the packaging, run by ctest like the others: a C++ program built against an
# installed copy of this build (cpp_consumer_test.cmake). It works in its own folder under
# the build folder and changes nothing else there.

set(SKELGRAPH_CONSUMER_FLAGS "")
if(SKELGRAPH_SANITIZE)
  set(SKELGRAPH_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME package.cpp_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cpp_consumer -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DEXTRA_FLAGS=${SKELGRAPH_CONSUMER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cpp_consumer_test.cmake)
set_tests_properties(package.cpp_consumer PROPERTIES TIMEOUT 300)
