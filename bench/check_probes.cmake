# ctest bench.probes: the probes every benchmark is read against run and give plausible
# figures. Runs bench_foundation's roofline benchmarks (EXE) briefly and checks that it exits
# cleanly and that every benchmark reports a core clock between 0.1 and 10 GHz (a chain the
# compiler folded away would read thousands) and a triad bandwidth above 0.1 GB/s.
execute_process(COMMAND ${EXE} --benchmark_filter=BM_roofline_triad --benchmark_min_time=0.01
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bench_foundation exited with ${rc}:\n${out}\n${err}")
endif()
string(REGEX MATCHALL "BM_roofline_triad[^\n]*" lines "${out}")
list(LENGTH lines n)
if(n EQUAL 0)
  message(FATAL_ERROR "no roofline benchmark ran:\n${out}")
endif()
foreach(line IN LISTS lines)
  # A plain number (Google Benchmark would print 1.2k for a thousand).
  if(NOT line MATCHES "core_GHz=([0-9.]+)( |$)")
    message(FATAL_ERROR "no plain core_GHz counter in: ${line}")
  endif()
  if(CMAKE_MATCH_1 LESS 0.1 OR CMAKE_MATCH_1 GREATER 10)
    message(FATAL_ERROR "implausible core clock ${CMAKE_MATCH_1} GHz in: ${line}")
  endif()
  if(NOT line MATCHES "roofline_GBs=([0-9.]+)( |$)" OR CMAKE_MATCH_1 LESS 0.1)
    message(FATAL_ERROR "implausible probe bandwidth in: ${line}")
  endif()
  message(STATUS "${line}")
endforeach()
