file(GLOB HELIWAKE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(HELIWAKE_BENCH_SOURCES)
  add_executable(heliwake_bench ${HELIWAKE_BENCH_SOURCES})
  target_link_libraries(heliwake_bench PRIVATE heliwake_reports benchmark::benchmark)
  target_compile_definitions(heliwake_bench PRIVATE HELIWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  heliwake_target_defaults(heliwake_bench)
endif()

# Fixed workloads for callgrind instruction counts (docs/performance.md).
add_executable(heliwake_count ${CMAKE_CURRENT_SOURCE_DIR}/count/count_main.cpp)
target_link_libraries(heliwake_count PRIVATE heliwake_reports)
target_compile_definitions(heliwake_count PRIVATE HELIWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
heliwake_target_defaults(heliwake_count)
