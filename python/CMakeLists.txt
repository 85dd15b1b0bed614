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
# The package skelgraph/ in this folder: the compiled module skelgraph._core beside the
# package's Python files (copied again whenever they change).
set_target_properties(skelgraph_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/skelgraph)
foreach(file __init__.py distributed.py)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/skelgraph/${file}
    ${CMAKE_CURRENT_BINARY_DIR}/skelgraph/${file} COPYONLY)
endforeach()
target_link_libraries(skelgraph_python PRIVATE skelgraph skelgraph_formats skelgraph_io
  nlohmann_json::nlohmann_json)
target_compile_definitions(skelgraph_python PRIVATE SKELGRAPH_VERSION="${PROJECT_VERSION}")
skelgraph_set_warnings(skelgraph_python)
message(STATUS "skelgraph: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
