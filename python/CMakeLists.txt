# The Python module `skelgraph` (pybind11): built into this build folder, so that
#   PYTHONPATH=<build>/python python3 -c 'import skelgraph'
# works without installing anything.
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "SKELGRAPH_BUILD_PYTHON is ON but pybind11 (or the Python headers) was "
    "not found: install pybind11-dev and python3-dev (scripts/setup.sh does), or configure "
    "with -DSKELGRAPH_BUILD_PYTHON=OFF")
endif()

file(GLOB SKELGRAPH_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (the core libraries are not LTO objects, so it gains nothing here).
pybind11_add_module(skelgraph_python MODULE NO_EXTRAS ${SKELGRAPH_PYTHON_SOURCES})
set_target_properties(skelgraph_python PROPERTIES
  OUTPUT_NAME skelgraph
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(skelgraph_python PRIVATE skelgraph skelgraph_formats skelgraph_io
  nlohmann_json::nlohmann_json)
target_compile_definitions(skelgraph_python PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph_python)
message(STATUS "skelgraph: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
