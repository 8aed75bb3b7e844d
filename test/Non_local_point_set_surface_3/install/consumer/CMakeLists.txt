# Copyright (c) 2026 The NLPSS package authors.
# SPDX-License-Identifier: GPL-3.0-or-later
#
# A separate CMake project using the installed package, as a CGAL user's project does:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<install prefix>
# Built and run by ../test_install.cmake (ctest -L install), which also gives
# NLPSS_EXPECTED_VERSION and NLPSS_EXPECTED_PREFIX: the package and its headers must come from
# that prefix, not from the source or build tree.
cmake_minimum_required(VERSION 3.16)
project(NLPSS_install_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(CGAL_Non_local_point_set_surface_3 ${NLPSS_EXPECTED_VERSION} REQUIRED)
get_target_property(headers CGAL::Non_local_point_set_surface_3 INTERFACE_INCLUDE_DIRECTORIES)
message(STATUS "NLPSS ${CGAL_Non_local_point_set_surface_3_VERSION}: ${CGAL_Non_local_point_set_surface_3_DIR}, headers ${headers}")
if(NLPSS_EXPECTED_PREFIX)
  get_filename_component(prefix "${NLPSS_EXPECTED_PREFIX}" REALPATH)
  foreach(path "${CGAL_Non_local_point_set_surface_3_DIR}" ${headers})
    get_filename_component(real "${path}" REALPATH)
    string(FIND "${real}/" "${prefix}/" at)
    if(NOT at EQUAL 0)
      message(FATAL_ERROR "${path} is not in the install prefix ${NLPSS_EXPECTED_PREFIX}")
    endif()
  endforeach()
endif()

add_executable(nlpss_install_consumer nlpss_install_consumer.cpp)
target_link_libraries(nlpss_install_consumer PRIVATE CGAL::Non_local_point_set_surface_3)
