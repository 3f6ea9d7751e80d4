# Warnings and sanitizer settings shared by every vilog target.
add_library(vilog_compile_options INTERFACE)
target_compile_options(vilog_compile_options INTERFACE
  -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(VILOG_SANITIZE)
  target_compile_options(vilog_compile_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(vilog_compile_options INTERFACE -fsanitize=address,undefined)
  # The sanitizer build (.ci/run: RelWithDebInfo) needs only line tables for its reports'
  # file:line; full debug information (-g) makes its objects several times larger and its compile
  # and link slower. GCC honours the last -g level, so -g1 here overrides the configuration's -g.
  # Other configurations (a Debug build for a debugger) keep what they ask for.
  target_compile_options(vilog_compile_options INTERFACE $<$<CONFIG:RelWithDebInfo>:-g1>)
  # Under ASan Eigen switches to its own aligned allocator; objects made inside Debian's
  # uninstrumented libceres and freed in our code then mismatch. glibc's malloc is 16-byte
  # aligned already, so tell Eigen to use it as it is.
  target_compile_definitions(vilog_compile_options INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
