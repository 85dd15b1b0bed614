# Tests of the packaging, run by ctest like the others: a C++ program built against an
# installed copy of this build (cpp_consumer_test.cmake) and of a core-only build
# (core_only_test.cmake), and `pip install` of the
# repository into a fresh venv (pip_install_test.py). Each works in its own folder under
# the build folder; neither changes the build folder itself.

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

# The core library alone, configured where no optional dependency can be found. It compiles
# the core a second time, so the sanitizer build (which checks code, not packaging) skips it.
if(NOT SKELGRAPH_SANITIZE)
  add_test(NAME package.core_only
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/core_only -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/core_only_test.cmake)
  set_tests_properties(package.core_only PROPERTIES TIMEOUT 900)
endif()

# The module pip builds is this build's skelgraph_python target (SKELGRAPH_PIP_BUILD_DIR,
# see setup.py), so the test costs a venv and a wheel, not a second build of the library.
if(SKELGRAPH_BUILD_PYTHON)
  add_test(NAME package.pip_install
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.py
      --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/pip_install
      --build-dir ${PROJECT_BINARY_DIR})
  set_tests_properties(package.pip_install PROPERTIES TIMEOUT 600)
endif()
