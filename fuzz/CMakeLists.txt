# libFuzzer targets, one per loader (SKELGRAPH_BUILD_FUZZERS=ON, clang only; scripts/fuzz.sh
# builds them into build-fuzz and runs them all). They link the libraries as every other
# program does (skelgraph::io and skelgraph::formats, and through them the core library); in a fuzz build all code is
# compiled with -fsanitize=fuzzer-no-link,address,undefined (cmake/CompilerOptions.cmake), so
# the fuzzer sees the libraries' coverage and the sanitizers check them. (That compiles the
# skeleton and the planners too, which no loader calls: one definition of what the libraries
# hold is worth the few minutes.)
#
# Adding a target: a fuzz_<name>.cpp defining LLVMFuzzerTestOneInput, one
# skelgraph_add_fuzzer(<name>) line below, and seeds in fuzz/corpus/<name>/.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SKELGRAPH_BUILD_FUZZERS needs clang with libFuzzer (Debian: clang, "
    "libclang-rt-14-dev); configure with -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "
    "(scripts/fuzz.sh does), not ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT SKELGRAPH_BUILD_IO)
  message(FATAL_ERROR "SKELGRAPH_BUILD_FUZZERS needs the map loaders: SKELGRAPH_BUILD_IO=ON")
endif()

function(skelgraph_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE skelgraph::io skelgraph::formats)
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
