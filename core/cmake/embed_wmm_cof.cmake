# Turns a coefficient file in NOAA's WMM.COF layout into a C++ source holding the table, so the
# core reads no file at run time (the same core runs in the browser):
#   line 1           "epoch  model-name  release-date"
#   lines 2..        "n m g h dg dh"   (nT, nT/yr), n = 1..MAX_DEGREE, m = 0..n in that order
#   last lines       9999...           (terminator)
# Usage: cmake -DCOF=in.COF -DOUT=out.cpp -DFUNCTION=wmm2025_coefficients -DMAX_DEGREE=12
#              -P embed_wmm_cof.cmake
# Any deviation from the layout stops the build with the file and line.
foreach(var COF OUT FUNCTION MAX_DEGREE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "embed_wmm_cof.cmake: -D${var}=... is required")
  endif()
endforeach()

file(STRINGS "${COF}" lines)
list(LENGTH lines line_count)
if(line_count LESS 2)
  message(FATAL_ERROR "${COF}: too short (${line_count} lines)")
endif()
list(GET lines 0 header)
if(NOT header MATCHES "^ *([0-9]+\\.[0-9]+) +([A-Za-z0-9_-]+) +([0-9/]+) *$")
  message(FATAL_ERROR "${COF}:1: expected \"epoch model release-date\", got \"${header}\"")
endif()
set(epoch "${CMAKE_MATCH_1}")
set(model_name "${CMAKE_MATCH_2}")
set(release_date "${CMAKE_MATCH_3}")

set(num "-?[0-9]+\\.[0-9]+")
set(rows "")
set(expect_n 1)
set(expect_m 0)
set(count 0)
set(terminated FALSE)
math(EXPR last "${line_count} - 1")
foreach(i RANGE 1 ${last})
  list(GET lines ${i} line)
  math(EXPR line_no "${i} + 1")
  if(line MATCHES "^ *9999+ *$")
    set(terminated TRUE)
    break()
  endif()
  if(NOT line MATCHES "^ *([0-9]+) +([0-9]+) +(${num}) +(${num}) +(${num}) +(${num}) *$")
    message(FATAL_ERROR "${COF}:${line_no}: expected \"n m g h dg dh\", got \"${line}\"")
  endif()
  if(NOT CMAKE_MATCH_1 EQUAL expect_n OR NOT CMAKE_MATCH_2 EQUAL expect_m)
    message(FATAL_ERROR "${COF}:${line_no}: expected n = ${expect_n}, m = ${expect_m}, got \"${line}\"")
  endif()
  string(APPEND rows "    {${CMAKE_MATCH_1}, ${CMAKE_MATCH_2}, ${CMAKE_MATCH_3}, ${CMAKE_MATCH_4}, ${CMAKE_MATCH_5}, ${CMAKE_MATCH_6}},\n")
  math(EXPR count "${count} + 1")
  if(expect_m EQUAL expect_n)
    math(EXPR expect_n "${expect_n} + 1")
    set(expect_m 0)
  else()
    math(EXPR expect_m "${expect_m} + 1")
  endif()
endforeach()
if(NOT terminated)
  message(FATAL_ERROR "${COF}: no 9999... terminator line")
endif()
math(EXPR degree "${expect_n} - 1")
if(NOT expect_m EQUAL 0 OR NOT degree EQUAL MAX_DEGREE)
  message(FATAL_ERROR "${COF}: coefficients end at n = ${expect_n}, m = ${expect_m}; expected all of degree ${MAX_DEGREE}")
endif()

get_filename_component(cof_name "${COF}" NAME)
file(WRITE "${OUT}" "// Generated at build time from assets/wmm/${cof_name} by core/cmake/embed_wmm_cof.cmake.
// Do not edit: edit the coefficient file.
#include \"magcone/wmm.hpp\"

namespace magcone {

const WmmCoefficientTable& ${FUNCTION}() {
  // n, m, g (nT), h (nT), dg (nT/yr), dh (nT/yr)
  static const WmmCoefficient kRows[] = {
${rows}  };
  static const WmmCoefficientTable kTable = {\"${model_name}\", ${epoch}, \"${release_date}\", kRows, ${count}};
  return kTable;
}

}  // namespace magcone
")
