# Warnings and sanitizer settings shared by every vilog target.
add_library(vilog_compile_options INTERFACE)
target_compile_options(vilog_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(VILOG_SANITIZE)
  target_compile_options(vilog_compile_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(vilog_compile_options INTERFACE -fsanitize=address,undefined)
  # Under ASan Eigen switches to its own aligned allocator; objects made inside Debian's
  # uninstrumented libceres and freed in our code then mismatch. glibc's malloc is 16-byte
  # aligned already, so tell Eigen to use it as it is.
  target_compile_definitions(vilog_compile_options INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
