# Google Benchmark suites: one executable per bench_*.cpp, all linked with the roofline
# probe (roofline.cpp) so every kernel reports its fraction of this machine's bandwidth
# measured in the same run.
find_package(benchmark CONFIG REQUIRED)

add_library(hydrofrac_bench_support STATIC roofline.cpp resident_memory.cpp)
target_include_directories(hydrofrac_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hydrofrac_bench_support PUBLIC hydrofrac::kernels benchmark::benchmark)

file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS _bench_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hydrofrac_bench_support benchmark::benchmark_main)
  if(TARGET hydrofrac::core)
    target_link_libraries(${name} PRIVATE hydrofrac::core)
  endif()
endforeach()

if(HYDROFRAC_BUILD_TESTS)  # the probes are checked in the release test run
  add_test(NAME bench.probes
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:bench_foundation>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_probes.cmake)
  set_tests_properties(bench.probes PROPERTIES LABELS "bench")
endif()
