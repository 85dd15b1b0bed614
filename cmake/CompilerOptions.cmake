# Warnings on and clean (-Wall -Wextra -Wconversion), as in KISS-ICP's CompilerOptions.
function(skelgraph_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion
    -Wno-sign-conversion -Wshadow -Wnon-virtual-dtor)
endfunction()

if(SKELGRAPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
