# Copyright (c) 2026 The NLPSS package authors.
# SPDX-License-Identifier: GPL-3.0-or-later
#
# The installed package (ctest -L install): `cmake --install` of the build tree into a fresh
# prefix, then a separate project (consumer/) that does find_package(CGAL_Non_local_point_set_surface_3
# <version>) from that prefix only, is built (one translation unit) and run.
#   cmake -DBUILD=<build tree> -DWORK=<scratch dir> -DCONSUMER=<consumer source> -DVERSION=<x.y.z>
#         -DGENERATOR=<generator> -DCXX=<compiler> [-DLAUNCHER=ccache] [-DDRIVER=ON] -P test_install.cmake
# DRIVER: the nlpss driver is part of the build and must be installed too.
cmake_minimum_required(VERSION 3.16)
foreach(v BUILD WORK CONSUMER VERSION GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "define ${v}")
  endif()
endforeach()
set(PREFIX "${WORK}/prefix")
file(REMOVE_RECURSE "${PREFIX}")
file(MAKE_DIRECTORY "${WORK}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "ok    ${what}")
  string(STRIP "${out}" out)
  set(output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${PREFIX}")

# Every header of the source tree is installed, with the package configuration.
get_filename_component(source_include "${CMAKE_CURRENT_LIST_DIR}/../../../include" ABSOLUTE)
file(GLOB_RECURSE headers RELATIVE "${source_include}" "${source_include}/*.h")
list(LENGTH headers count)
if(count LESS 10)
  message(FATAL_ERROR "only ${count} headers found in ${source_include}")
endif()
foreach(h ${headers})
  if(NOT EXISTS "${PREFIX}/include/${h}")
    message(FATAL_ERROR "${h} not installed into ${PREFIX}/include")
  endif()
endforeach()
file(GLOB_RECURSE config "${PREFIX}/*/CGAL_Non_local_point_set_surface_3Config.cmake")
if(NOT config)
  message(FATAL_ERROR "no CGAL_Non_local_point_set_surface_3Config.cmake under ${PREFIX}")
endif()
message(STATUS "ok    ${count} headers and ${config}")

set(launcher "")
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
set(consumer_build "${WORK}/consumer-build")
file(REMOVE_RECURSE "${consumer_build}")
run("configure the consumer" ${CMAKE_COMMAND} -S "${CONSUMER}" -B "${consumer_build}" -G "${GENERATOR}"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_COMPILER=${CXX}" ${launcher} "-DCMAKE_PREFIX_PATH=${PREFIX}"
    "-DNLPSS_EXPECTED_VERSION=${VERSION}" "-DNLPSS_EXPECTED_PREFIX=${PREFIX}")
string(REGEX MATCH "NLPSS [^\n]*" found "${output}")
message(STATUS "      ${found}")
run("build the consumer" ${CMAKE_COMMAND} --build "${consumer_build}")
run("run the consumer" "${consumer_build}/nlpss_install_consumer")
message(STATUS "      ${output}")

if(DRIVER)
  run("installed driver: nlpss --help" "${PREFIX}/bin/nlpss" --help)
endif()
