# Warnings on and clean (-Wall -Wextra -Wconversion), as in KISS-ICP's CompilerOptions.
function(skelgraph_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion
    -Wno-sign-conversion -Wshadow -Wnon-virtual-dtor)
endfunction()

# -fno-sanitize-recover: undefined behaviour aborts, so it fails the test that hit it.
if(SKELGRAPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Coverage instrumentation for libFuzzer on everything compiled; the fuzz targets add
# -fsanitize=fuzzer (libFuzzer's main) when linking (fuzz/CMakeLists.txt).
if(SKELGRAPH_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
