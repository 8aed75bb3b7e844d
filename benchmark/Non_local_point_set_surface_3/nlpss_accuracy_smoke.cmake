# SPDX-License-Identifier: GPL-3.0-or-later
# Smoke test of nlpss_accuracy: runs one tiny case with the cheap methods, the two-step
# baseline and the NLPSS t0 sweep (both run NLPSS) and PCL's MLS (a comment line when built
# without PCL), on re-estimated and refined normals; fails on a non-zero exit (crash included)
# or on output that scripts/bench.sh could not parse.
#   cmake -DPROGRAM=path/to/nlpss_accuracy -P nlpss_accuracy_smoke.cmake
execute_process(COMMAND ${PROGRAM} sphere 1500 0.5 methods=apss,jet,twostep,pcl,nlbest scales=3,6 jet_k=12 jet_iter=1
                        two_scales=3 pcl_r=6 nl_t0=9,15 pca_normals=12 refine_normals=6 renormal=1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nlpss_accuracy exited with ${rc}\n${out}\n${err}")
endif()
# The case names hold ';', CMake's list separator: protect them before splitting into lines.
string(REPLACE ";" "<sc>" safe "${out}")
string(REPLACE "\n" ";" lines "${safe}")
set(num "[-+0-9.eE]+")
set(rows 0)
set(has_header FALSE)
set(methods apss jet twostep pcl nlbest)
foreach(m IN LISTS methods)
  set(has_best_${m} FALSE)
endforeach()
foreach(l IN LISTS lines)
  if(l STREQUAL "" OR l MATCHES "^#")
    continue()
  endif()
  if(l STREQUAL "case,method,role,params,rms,p95,normal_deg,seconds,rms_edges")
    set(has_header TRUE)
    continue()
  endif()
  if(NOT l MATCHES "^sphere<sc>N=1500<sc>sigma=0.5<sc>uniform,[a-z]+,(input|sweep|best),[^,]*,${num},${num},${num},${num},$")
    message(FATAL_ERROR "malformed result line: '${l}'")
  endif()
  foreach(m IN LISTS methods)
    if(l MATCHES ",${m},best,")
      set(has_best_${m} TRUE)
    endif()
  endforeach()
  math(EXPR rows "${rows} + 1")
endforeach()
# input + 2 APSS sweep lines + best + 1 jet sweep line + best + 1 two-step line + best
# + 2 NLPSS t0 lines + best (+ 1 PCL line + best, unless built without PCL)
set(expected 11)
if(out MATCHES "# pcl: nlpss_accuracy was built without PCL")
  set(has_best_pcl TRUE)
else()
  set(expected 13)
endif()
if(NOT has_header OR NOT has_best_apss OR NOT has_best_jet OR NOT has_best_twostep OR NOT has_best_pcl
   OR NOT has_best_nlbest OR NOT rows EQUAL expected)
  message(FATAL_ERROR "unexpected output (${rows} result lines):\n${out}")
endif()
message(STATUS "nlpss_accuracy smoke: ${rows} well-formed result lines")
# Invalid values of the normal keys: a clean error (exit 2), never a crash.
foreach(bad pca_normals=0 jet_normals=-3 jet_normals=2.5 renormal=-1 renormal=nan)
  execute_process(COMMAND ${PROGRAM} sphere 1500 0.5 methods=apss scales=3 ${bad}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "invalid parameter")
    message(FATAL_ERROR "nlpss_accuracy ${bad}: exit ${rc}, expected 2 with an invalid-parameter message\n${err}")
  endif()
endforeach()
