# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.16)
project(Non_local_point_set_surface_3_Examples LANGUAGES CXX)
if(NOT TARGET CGAL::Non_local_point_set_surface_3)
  find_package(CGAL_Non_local_point_set_surface_3 REQUIRED)
endif()

include(GNUInstallDirs)

# The command-line driver (see `nlpss --help` and README.md).
add_executable(nlpss nlpss.cpp nlpss_cli_reconstruct.cpp)
target_link_libraries(nlpss PRIVATE CGAL::Non_local_point_set_surface_3)
install(TARGETS nlpss RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Built-in noisy samples of the procedural ground-truth shapes, and distances to the truth
# (for scripts/demo.sh and the driver's tests).
add_executable(nlpss_make_demo_data nlpss_make_demo_data.cpp)
target_include_directories(nlpss_make_demo_data PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../../test/Non_local_point_set_surface_3/include)
target_link_libraries(nlpss_make_demo_data PRIVATE CGAL::Non_local_point_set_surface_3)

# The user-manual example (filtering in under 80 lines).
add_executable(nlpss_smooth_point_set nlpss_smooth_point_set.cpp)
target_link_libraries(nlpss_smooth_point_set PRIVATE CGAL::Non_local_point_set_surface_3)

# The driver's command-line tests (label "cli"): every subcommand and every bad input.
if(BUILD_TESTING)
  add_test(NAME nlpss_cli
           COMMAND ${CMAKE_COMMAND} -DNLPSS=$<TARGET_FILE:nlpss> -DDATA=$<TARGET_FILE:nlpss_make_demo_data>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/../../test/Non_local_point_set_surface_3/test_cli.cmake)
  set_tests_properties(nlpss_cli PROPERTIES LABELS cli TIMEOUT 300)
endif()

# The reconstruction examples: one call; make_surface_mesh on the implicit function; parallel
# Mesh_3; NLPSS filtering and CGAL's Poisson. Each runs on its built-in samples in the test
# suite (label "examples").
foreach(example nlpss_surface_reconstruction nlpss_surface_mesher nlpss_mesh_3 nlpss_poisson_reconstruction)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE CGAL::Non_local_point_set_surface_3)
  if(BUILD_TESTING)
    add_test(NAME example_${example} COMMAND ${example} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(example_${example} PROPERTIES LABELS examples TIMEOUT 300
                         FAIL_REGULAR_EXPRESSION " 0 faces")
  endif()
endforeach()

# A scan in a CGAL::Point_set_3: PLY in, outlier removal and filtering, PLY out with every
# property kept (issue 16). Runs on its built-in scan in the test suite (label "examples").
add_executable(nlpss_point_set_3 nlpss_point_set_3.cpp)
target_link_libraries(nlpss_point_set_3 PRIVATE CGAL::Non_local_point_set_surface_3)
if(BUILD_TESTING)
  add_test(NAME example_nlpss_point_set_3 COMMAND nlpss_point_set_3 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example_nlpss_point_set_3 PROPERTIES LABELS examples TIMEOUT 300)
endif()
