# cmake -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=... [-DBUILD_TYPE=...]
#   -P core_only_test.cmake
# Configures the repository with every optional part off and every optional dependency made
# unfindable (CMAKE_DISABLE_FIND_PACKAGE_*: a find_package of one fails the configure), builds
# the core library, and builds and runs examples/cpp_consumer against its install: the core
# needs Eigen, nanoflann and Qhull only.
foreach(var SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "core_only_test: -D${var}=... is required")
  endif()
endforeach()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "core_only_test: ${step} failed (${rc}):\n${out}")
  endif()
endfunction()

set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
set(configure_args -S ${SOURCE_DIR} -B ${build} -G ${GENERATOR}
  -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DSKELGRAPH_BUILD_FORMATS=OFF -DSKELGRAPH_BUILD_IO=OFF
  -DSKELGRAPH_BUILD_VIEWER=OFF -DSKELGRAPH_BUILD_CLI=OFF -DSKELGRAPH_BUILD_PYTHON=OFF
  -DSKELGRAPH_BUILD_ROS=OFF -DSKELGRAPH_BUILD_TESTS=OFF)
foreach(package nlohmann_json yaml-cpp PCL octomap MPI CLI11 PNG GTest pybind11 Python
    benchmark PkgConfig)
  list(APPEND configure_args -DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON)
endforeach()
if(DEFINED BUILD_TYPE AND NOT BUILD_TYPE STREQUAL "")
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
run("configuring the core alone" ${CMAKE_COMMAND} ${configure_args})
run("building the core alone" ${CMAKE_COMMAND} --build ${build} --target skelgraph)
execute_process(COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${build} -DSOURCE_DIR=${SOURCE_DIR}
    -DWORK_DIR=${WORK_DIR}/consumer -DGENERATOR=${GENERATOR} -DCXX_COMPILER=${CXX_COMPILER}
    -DBUILD_TYPE=${BUILD_TYPE} -P ${CMAKE_CURRENT_LIST_DIR}/cpp_consumer_test.cmake
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "core_only_test: the consumer of the core-only install failed")
endif()
