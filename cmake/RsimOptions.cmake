# Compiler warnings and sanitizers shared by every rsim target (apply with rsim_target_defaults()).
add_library(rsim_compile_options INTERFACE)
target_compile_options(rsim_compile_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                      -Wnon-virtual-dtor -Wold-style-cast
                                                      # designated initializers default the rest
                                                      -Wno-missing-field-initializers)
if(RSIM_WERROR)
  target_compile_options(rsim_compile_options INTERFACE -Werror)
endif()
if(RSIM_SANITIZE)
  string(REPLACE ";" "," _rsim_san "${RSIM_SANITIZE}")
  target_compile_options(rsim_compile_options INTERFACE -fsanitize=${_rsim_san} -fno-omit-frame-pointer
                                                        -fno-sanitize-recover=all)
  target_link_options(rsim_compile_options INTERFACE -fsanitize=${_rsim_san})
endif()

# Every rsim source file includes repo-rooted paths ("manifest/manifest.h").
function(rsim_target_defaults target)
  target_link_libraries(${target} PRIVATE rsim_compile_options)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# GNU gold links rsim's ~75 executables (tests, benchmarks, the CLI) in about 40 % of the time of
# the default BFD linker (0.9 s against 2.1 s for a test binary on the CI machine). It ships with
# binutils, so it is wherever GCC is; without it, the default linker is used.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=gold" RSIM_HAS_GOLD)
if(RSIM_HAS_GOLD)
  add_link_options(-fuse-ld=gold)
endif()
