# `cmake --install`: the public headers, the libraries (static, their dependencies found
# again by skelgraphConfig.cmake), the CLI, and a CMake package, so that another project
# can `find_package(skelgraph CONFIG REQUIRED)` and link skelgraph::skelgraph.
# examples/cpp_consumer is such a project; tests/ builds it against an installed copy.
include(CMakePackageConfigHelpers)

# Export sets: the core library (and the CLI), and the components a consumer asks for
# (find_package(skelgraph CONFIG REQUIRED COMPONENTS formats io)): skelgraph::formats, so
# that only those who read or write files need nlohmann_json and yaml-cpp found, and
# skelgraph::io, so that only those who load maps need PCL and OctoMap.
set(SKELGRAPH_INSTALL_TARGETS skelgraph)
if(SKELGRAPH_BUILD_CLI)
  list(APPEND SKELGRAPH_INSTALL_TARGETS skelgraph_cli)
endif()
install(TARGETS ${SKELGRAPH_INSTALL_TARGETS} EXPORT skelgraphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(SKELGRAPH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/skelgraph)
install(EXPORT skelgraphTargets NAMESPACE skelgraph:: DESTINATION ${SKELGRAPH_CMAKE_DIR})
if(SKELGRAPH_BUILD_FORMATS)
  install(TARGETS skelgraph_formats EXPORT skelgraphFormatsTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT skelgraphFormatsTargets NAMESPACE skelgraph::
    DESTINATION ${SKELGRAPH_CMAKE_DIR})
endif()
if(SKELGRAPH_BUILD_IO)
  install(TARGETS skelgraph_io EXPORT skelgraphIoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT skelgraphIoTargets NAMESPACE skelgraph:: DESTINATION ${SKELGRAPH_CMAKE_DIR})
endif()

# The public headers include only each other, the standard library and Eigen. Those that
# declare a component's functions are left out without that component.
set(SKELGRAPH_HEADER_EXCLUDE)
if(NOT SKELGRAPH_BUILD_IO)
  list(APPEND SKELGRAPH_HEADER_EXCLUDE PATTERN io.hpp EXCLUDE PATTERN map_pipeline.hpp EXCLUDE)
endif()
if(NOT SKELGRAPH_BUILD_FORMATS)
  foreach(header graph_io.hpp graph_formats.hpp params_file.hpp eval_report_json.hpp)
    list(APPEND SKELGRAPH_HEADER_EXCLUDE PATTERN ${header} EXCLUDE)
  endforeach()
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/skelgraph
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${SKELGRAPH_HEADER_EXCLUDE})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/skelgraphConfig.cmake.in
  ${PROJECT_BINARY_DIR}/skelgraphConfig.cmake INSTALL_DESTINATION ${SKELGRAPH_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same minor version matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/skelgraphConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/skelgraphConfig.cmake
  ${PROJECT_BINARY_DIR}/skelgraphConfigVersion.cmake DESTINATION ${SKELGRAPH_CMAKE_DIR})
