# Warnings and sanitizer settings shared by every vilog target.
add_library(vilog_compile_options INTERFACE)
target_compile_options(vilog_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(VILOG_SANITIZE)
  target_compile_options(vilog_compile_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(vilog_compile_options INTERFACE -fsanitize=address,undefined)
endif()
