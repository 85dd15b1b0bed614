# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=...
#   [-DBUILD_TYPE=...] [-DEXTRA_FLAGS=...] [-DMAZE_SIZE=...]
#   -P cpp_consumer_test.cmake
# Installs BUILD_DIR into a fresh prefix, builds examples/cpp_consumer against it (only
# through find_package: the source tree is not on its include path) and runs it; fails
# unless it prints a graph with vertices and edges.
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cpp_consumer_test: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED MAZE_SIZE)
  set(MAZE_SIZE 21)
endif()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cpp_consumer_test: ${step} failed (${rc}):\n${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/skelgraph/pipeline.hpp lib/cmake/skelgraph/skelgraphConfig.cmake
    lib/cmake/skelgraph/skelgraphConfigVersion.cmake lib/cmake/skelgraph/skelgraphTargets.cmake)
  string(REPLACE "lib/" "" file_in_libdir ${file})
  file(GLOB found ${prefix}/${file} ${prefix}/lib*/${file_in_libdir})
  if(NOT found)
    message(FATAL_ERROR "cpp_consumer_test: the install has no ${file}")
  endif()
endforeach()

set(configure_args -S ${SOURCE_DIR}/examples/cpp_consumer -B ${consumer_build}
  -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(DEFINED BUILD_TYPE AND NOT BUILD_TYPE STREQUAL "")
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(DEFINED EXTRA_FLAGS AND NOT EXTRA_FLAGS STREQUAL "")
  # A sanitized library needs the sanitizer runtimes in the program that links it.
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${EXTRA_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}")
endif()
run("configuring examples/cpp_consumer" ${CMAKE_COMMAND} ${configure_args})
run("building examples/cpp_consumer" ${CMAKE_COMMAND} --build ${consumer_build})
run("skelgraph_consumer" ${consumer_build}/skelgraph_consumer ${MAZE_SIZE})
message(STATUS "${run_output}")
if(NOT run_output MATCHES "[1-9][0-9]* vertices, [1-9][0-9]* edges")
  message(FATAL_ERROR "cpp_consumer_test: expected a non-empty graph, got:\n${run_output}")
endif()
