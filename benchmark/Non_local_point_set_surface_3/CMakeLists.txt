# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(Non_local_point_set_surface_3_Benchmarks LANGUAGES CXX)
if(NOT TARGET CGAL::Non_local_point_set_surface_3)
  find_package(CGAL_Non_local_point_set_surface_3 REQUIRED)
endif()
set(NLPSS_TEST_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/../../test/Non_local_point_set_surface_3/include)
add_executable(nlpss_accuracy nlpss_accuracy.cpp pcl_mls.cpp)
target_include_directories(nlpss_accuracy PRIVATE ${NLPSS_TEST_INCLUDE})
target_link_libraries(nlpss_accuracy PRIVATE CGAL::Non_local_point_set_surface_3)
# Optional baseline: PCL's MovingLeastSquares (Debian libpcl-dev), compiled in pcl_mls.cpp only.
# Found by hand: PCLConfig.cmake drags in VTK, whose Debian config fails without its optional
# packages, and it puts /usr/include on the include path.
option(NLPSS_BENCHMARK_WITH_PCL "Compare with PCL MovingLeastSquares when PCL is found" ON)
if(NLPSS_BENCHMARK_WITH_PCL)
  find_path(NLPSS_PCL_INCLUDE_DIR pcl/surface/mls.h PATH_SUFFIXES pcl-1.15 pcl-1.14 pcl-1.13 pcl-1.12 pcl-1.11 pcl-1.10)
  set(NLPSS_PCL_LIBRARIES)
  foreach(c surface search kdtree common)
    find_library(NLPSS_PCL_${c} pcl_${c})
    list(APPEND NLPSS_PCL_LIBRARIES ${NLPSS_PCL_${c}})
  endforeach()
endif()
if(NLPSS_BENCHMARK_WITH_PCL AND NLPSS_PCL_INCLUDE_DIR AND NLPSS_PCL_surface AND NLPSS_PCL_search AND NLPSS_PCL_kdtree
   AND NLPSS_PCL_common)
  # Debian's PCL is built for the generic x86-64. With the rest of the program built with
  # -march=native (even with Eigen's alignment capped at PCL's 16 bytes, even with pcl_mls.cpp
  # alone generic), PCL's MLS freed memory it did not own inside the library (the library's
  # calls bind to the program's copies of inline Eigen code): a program with PCL is generic.
  # Generic code filters 1.66 times slower (blob, 413k: 98 s against 59 s; the sums' float
  # matrix products without AVX), so nlpss_accuracy stays native and without PCL, and
  # nlpss_accuracy_pcl, the same program for generic x86-64 with PCL, runs the `pcl` method.
  add_executable(nlpss_accuracy_pcl nlpss_accuracy.cpp pcl_mls.cpp)
  target_include_directories(nlpss_accuracy_pcl PRIVATE ${NLPSS_TEST_INCLUDE} ${NLPSS_PCL_INCLUDE_DIR})
  target_compile_definitions(nlpss_accuracy_pcl PRIVATE NLPSS_WITH_PCL)
  target_compile_options(nlpss_accuracy_pcl PRIVATE -march=x86-64 -mtune=generic)
  target_link_libraries(nlpss_accuracy_pcl PRIVATE CGAL::Non_local_point_set_surface_3 ${NLPSS_PCL_LIBRARIES})
  message(STATUS "PCL found (${NLPSS_PCL_INCLUDE_DIR}): nlpss_accuracy_pcl compares with pcl::MovingLeastSquares")
else()
  message(STATUS "PCL MLS baseline not built (Debian libpcl-dev missing, or NLPSS_BENCHMARK_WITH_PCL=OFF)")
endif()
if(BUILD_TESTING)
  add_test(NAME nlpss_accuracy_smoke COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:nlpss_accuracy>
           -P ${CMAKE_CURRENT_SOURCE_DIR}/nlpss_accuracy_smoke.cmake)
  set_tests_properties(nlpss_accuracy_smoke PROPERTIES LABELS "core" TIMEOUT 60)
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_local_models bench_local_models.cpp)
  target_include_directories(bench_local_models PRIVATE ${NLPSS_TEST_INCLUDE})
  target_link_libraries(bench_local_models PRIVATE CGAL::Non_local_point_set_surface_3 benchmark::benchmark)
  if(BUILD_TESTING)
    add_test(NAME benchmark_smoke COMMAND bench_local_models --benchmark_filter=Smoke)
    set_tests_properties(benchmark_smoke PROPERTIES LABELS "core")
  endif()
else()
  message(STATUS "Google Benchmark not found: bench_local_models skipped")
endif()

# Reconstruction benchmark (issue 4): evaluations per second and meshing time versus N.
add_executable(bench_reconstruction bench_reconstruction.cpp)
target_include_directories(bench_reconstruction PRIVATE ${NLPSS_TEST_INCLUDE})
target_link_libraries(bench_reconstruction PRIVATE CGAL::Non_local_point_set_surface_3)
if(BUILD_TESTING)
  add_test(NAME bench_reconstruction_smoke COMMAND bench_reconstruction 1500 model=apss evals=200 radius=6)
  set_tests_properties(bench_reconstruction_smoke PROPERTIES LABELS "core" TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "vertex_rms_pc [0-9.]+")
endif()
