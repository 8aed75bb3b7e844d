# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(Non_local_point_set_surface_3_Tests LANGUAGES CXX)
if(NOT TARGET CGAL::Non_local_point_set_surface_3)  # configured on its own
  include(CTest)
  find_package(CGAL_Non_local_point_set_surface_3 REQUIRED)
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

set(NLPSS_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../../../shared/data" CACHE PATH "third-party data sets")

# nlpss_test(NAME SOURCES... [LABELS labels...]): "core" marks the small tests that
# `scripts/test.sh --sanitize` also runs under ASan and UBSan.
function(nlpss_test name)
  cmake_parse_arguments(T "" "" "LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PRIVATE CGAL::Non_local_point_set_surface_3 GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE NLPSS_SHARED_DATA="${NLPSS_SHARED_DATA}")
  set(props TIMEOUT 600)
  if(T_LABELS)
    list(APPEND props LABELS "${T_LABELS}")
  endif()
  # NO_PRETTY_VALUES: the parameterised suites name their cases (INSTANTIATE_TEST_SUITE_P's 4th
  # argument); without it CMake 3.25 appends "# GetParam() = 32-byte object <..>" to those names.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES ${props})
endfunction()

nlpss_test(test_local_models test_local_models.cpp LABELS core)
nlpss_test(test_nlpss test_nlpss.cpp)
nlpss_test(test_reconstruction test_reconstruction.cpp)
# A CGAL user's path (issue 16): CGAL::Point_set_3 with extra properties through every point set
# processing function, bit-for-bit against the std::vector path (the reconstruction on a
# Point_set_3 is in test_reconstruction).
nlpss_test(test_point_set_3 test_point_set_3.cpp LABELS core)
# The free functions, the operator, the implicit function and the reconstruction with Epeck and
# Simple_cartesian<float>: the Epick results, bit-for-bit (rounded to float for float data).
nlpss_test(test_kernels test_kernels.cpp)

# Reliability (issue 8): the bad-input catalogue data/bad_input/ (user manual, "Bad Input"), the
# t0 bound with outliers, determinism across runs and threads; the driver on the catalogue.
nlpss_test(test_reliability test_reliability.cpp LABELS core)
target_compile_definitions(test_reliability PRIVATE NLPSS_BAD_INPUT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/bad_input")
if(TARGET nlpss)
  add_test(NAME nlpss_cli_bad_input
           COMMAND ${CMAKE_COMMAND} -DNLPSS=$<TARGET_FILE:nlpss> -DCATALOGUE=${CMAKE_CURRENT_SOURCE_DIR}/data/bad_input
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_input -P ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_bad_input.cmake)
  set_tests_properties(nlpss_cli_bad_input PROPERTIES LABELS cli TIMEOUT 300)
endif()
# The installed package (issue 16): `cmake --install` of this build into a scratch prefix, then a
# separate project doing find_package(CGAL_Non_local_point_set_surface_3) there is built and run
# (install/test_install.cmake). Needs the build done (the driver is installed too). Not when
# this directory is configured on its own against an installed package.
if(TARGET Non_local_point_set_surface_3)
  set(driver OFF)
  if(TARGET nlpss)
    set(driver ON)
  endif()
  add_test(NAME nlpss_install
           COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test
                   -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer -DVERSION=${Non_local_point_set_surface_3_VERSION}
                   -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                   -DDRIVER=${driver} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.cmake)
  set_tests_properties(nlpss_install PROPERTIES LABELS install TIMEOUT 600)
endif()
option(NLPSS_BUILD_FUZZER "Build the libFuzzer target (clang only; see scripts/test.sh --fuzz)" OFF)
if(NLPSS_BUILD_FUZZER)
  add_subdirectory(fuzz)
endif()
