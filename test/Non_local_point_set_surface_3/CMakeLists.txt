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

function(nlpss_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PRIVATE CGAL::Non_local_point_set_surface_3 GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE NLPSS_SHARED_DATA="${NLPSS_SHARED_DATA}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

nlpss_test(test_local_models test_local_models.cpp)
nlpss_test(test_nlpss test_nlpss.cpp)
nlpss_test(test_reconstruction test_reconstruction.cpp)
