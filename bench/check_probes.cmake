# ctest bench.probes: the probes every benchmark is read against run and give plausible
# figures. Runs bench_foundation's roofline benchmarks (EXE) briefly and checks that it exits
# cleanly and that every benchmark reports a core clock between 0.1 and 10 GHz (a chain the
# compiler folded away would read thousands), 0.5 to 16 independent adds per cycle and a
# triad bandwidth above 0.1 GB/s, and on two threads a two-core clock of 0.05 to 10 GHz.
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
# Counter `name` of benchmark output `line` is a plain number (Google Benchmark would print
# 1.2k for a thousand) within [lo, hi].
function(check_counter line name lo hi)
  if(NOT line MATCHES "${name}=([0-9.]+)( |$)")
    message(FATAL_ERROR "no plain ${name} counter in: ${line}")
  endif()
  if(CMAKE_MATCH_1 LESS ${lo} OR CMAKE_MATCH_1 GREATER ${hi})
    message(FATAL_ERROR "implausible ${name} ${CMAKE_MATCH_1} (not in ${lo}-${hi}) in: ${line}")
  endif()
endfunction()
foreach(line IN LISTS lines)
  check_counter("${line}" core_GHz 0.1 10)
  # Four independent chains: about one add per cycle at the least (the dependent chain's rate),
  # and no more than the widest cores' integer units.
  check_counter("${line}" core_adds_per_cycle 0.5 16)
  check_counter("${line}" roofline_GBs 0.1 1e9)
  # on two threads also the slower of two clock probes run at once (half the clock when the
  # two share one core)
  if(line MATCHES "threads:2")
    check_counter("${line}" two_core_GHz 0.05 10)
  endif()
  message(STATUS "${line}")
endforeach()
