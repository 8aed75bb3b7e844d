# SPDX-License-Identifier: GPL-3.0-or-later
# The libFuzzer target (clang only): configured with -DNLPSS_BUILD_FUZZER=ON by
# `scripts/test.sh --fuzz` in its own build directory.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "NLPSS_BUILD_FUZZER needs clang (libFuzzer); no fuzz target")
  return()
endif()
add_executable(fuzz_read_and_filter fuzz_read_and_filter.cpp)
target_include_directories(fuzz_read_and_filter PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(fuzz_read_and_filter PRIVATE CGAL::Non_local_point_set_surface_3)
target_compile_options(fuzz_read_and_filter PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                       -fno-omit-frame-pointer -g -O1)
target_link_options(fuzz_read_and_filter PRIVATE -fsanitize=fuzzer,address,undefined)
