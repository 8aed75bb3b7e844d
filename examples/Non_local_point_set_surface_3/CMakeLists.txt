# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(Non_local_point_set_surface_3_Examples LANGUAGES CXX)
if(NOT TARGET CGAL::Non_local_point_set_surface_3)
  find_package(CGAL_Non_local_point_set_surface_3 REQUIRED)
endif()
