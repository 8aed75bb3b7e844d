# Copyright (c) 2026 The NLPSS package authors.
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(Non_local_point_set_surface_3 VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(CTest)  # before CGAL, as CGAL's own packages do
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(CGAL_Eigen3_support)
find_package(TBB QUIET)
include(CGAL_TBB_support)
find_package(nanoflann REQUIRED)

# The package: a header-only INTERFACE target.
add_library(Non_local_point_set_surface_3 INTERFACE)
add_library(CGAL::Non_local_point_set_surface_3 ALIAS Non_local_point_set_surface_3)
target_include_directories(Non_local_point_set_surface_3 INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(Non_local_point_set_surface_3 INTERFACE cxx_std_17)
target_link_libraries(Non_local_point_set_surface_3 INTERFACE CGAL::CGAL CGAL::Eigen3_support nanoflann::nanoflann)
if(TARGET CGAL::TBB_support)
  target_link_libraries(Non_local_point_set_surface_3 INTERFACE CGAL::TBB_support)
  message(STATUS "NLPSS: TBB found, parallel algorithms enabled")
else()
  message(STATUS "NLPSS: TBB not found, everything runs sequentially")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Non_local_point_set_surface_3 EXPORT NLPSSTargets)
install(EXPORT NLPSSTargets NAMESPACE CGAL:: FILE CGAL_Non_local_point_set_surface_3Targets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_Non_local_point_set_surface_3)
configure_package_config_file(cmake/CGAL_Non_local_point_set_surface_3Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/CGAL_Non_local_point_set_surface_3Config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_Non_local_point_set_surface_3)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/CGAL_Non_local_point_set_surface_3ConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/CGAL_Non_local_point_set_surface_3Config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/CGAL_Non_local_point_set_surface_3ConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/CGAL_Non_local_point_set_surface_3)

# The package's own programs (driver, examples, tests, benchmarks) for the building machine's
# instruction set: the non-local sums are matrix products and exponentials that Eigen runs 2-4x
# as fast with AVX2/AVX-512 and FMA as with the SSE2 baseline (413k samples: 81 s against
# 115 s). Without contraction into FMAs (-ffp-contract=off): GCC contracts each inlined copy of
# a function on its own, and the same call gave results differing in the last bit at different
# call sites (a sequential and a parallel loop); Eigen's kernels use FMA explicitly anyway.
# A program of a user is compiled with that user's flags: the INTERFACE target adds none.
option(NLPSS_NATIVE_ARCH "Compile the package's programs with -march=native" ON)
if(NLPSS_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native NLPSS_HAS_MARCH_NATIVE)
  if(NLPSS_HAS_MARCH_NATIVE)
    add_compile_options(-march=native -ffp-contract=off)
  endif()
endif()

option(NLPSS_BUILD_EXAMPLES "Build the examples and the nlpss driver" ON)
option(NLPSS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
if(NLPSS_BUILD_EXAMPLES)
  add_subdirectory(examples/Non_local_point_set_surface_3)
endif()
if(BUILD_TESTING)
  add_subdirectory(test/Non_local_point_set_surface_3)
  # The manual, as scripts/doc.sh builds it into <build>/doc/html; fails on any Doxygen warning
  # that doc/Non_local_point_set_surface_3/tolerated_warnings.txt does not list.
  find_program(NLPSS_DOXYGEN doxygen)
  if(NLPSS_DOXYGEN)
    add_test(NAME doc_build COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/doc.sh --output ${CMAKE_BINARY_DIR}/doc)
    set_tests_properties(doc_build PROPERTIES LABELS doc TIMEOUT 300 ENVIRONMENT "DOXYGEN=${NLPSS_DOXYGEN}")
  else()
    message(STATUS "NLPSS: doxygen not found, no doc_build test (scripts/doc.sh installs it)")
  endif()
endif()
if(NLPSS_BUILD_BENCHMARKS)
  add_subdirectory(benchmark/Non_local_point_set_surface_3)
endif()
