# libFuzzer targets, one per loader (SKELGRAPH_BUILD_FUZZERS=ON, clang only; scripts/fuzz.sh
# builds them into build-fuzz and runs them all). The library code they reach is compiled
# with -fsanitize=fuzzer-no-link,address,undefined (cmake/CompilerOptions.cmake), so the
# fuzzer sees its coverage and the sanitizers check it. Only the loaders' sources are built:
# io, graph and params (not the skeleton or the planners, which no loader calls).
#
# Adding a target: a fuzz_<name>.cpp defining LLVMFuzzerTestOneInput, one
# skelgraph_add_fuzzer(<name>) line below, and seeds in fuzz/corpus/<name>/.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SKELGRAPH_BUILD_FUZZERS needs clang with libFuzzer (Debian: clang, "
    "libclang-rt-14-dev); configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "
    "(scripts/fuzz.sh does), not ${CMAKE_CXX_COMPILER_ID}")
endif()

file(GLOB SKELGRAPH_FUZZ_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/io/*.cpp ${PROJECT_SOURCE_DIR}/src/graph/*.cpp
  ${PROJECT_SOURCE_DIR}/src/params/*.cpp)
add_library(skelgraph_fuzz_loaders STATIC ${SKELGRAPH_FUZZ_LIBRARY_SOURCES})
target_include_directories(skelgraph_fuzz_loaders PUBLIC ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/src)
target_include_directories(skelgraph_fuzz_loaders SYSTEM PRIVATE ${PCL_INCLUDE_DIRS}
  ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(skelgraph_fuzz_loaders PRIVATE ${PCL_DEFINITIONS}
  SKELGRAPH_VERSION="${PROJECT_VERSION}")
target_link_libraries(skelgraph_fuzz_loaders PUBLIC Eigen3::Eigen
  PRIVATE pcl_io pcl_common nlohmann_json::nlohmann_json yaml-cpp ${OCTOMAP_LIBRARIES})

function(skelgraph_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE skelgraph_fuzz_loaders)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

skelgraph_add_fuzzer(pcd)
skelgraph_add_fuzzer(ply)
skelgraph_add_fuzzer(graph_json)
skelgraph_add_fuzzer(params_yaml)
skelgraph_add_fuzzer(params_json)
skelgraph_add_fuzzer(set_override)
skelgraph_add_fuzzer(xyz)
skelgraph_add_fuzzer(obj)
skelgraph_add_fuzzer(stl)
skelgraph_add_fuzzer(octomap_bt)
skelgraph_add_fuzzer(octomap_ot)
