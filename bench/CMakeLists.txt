# Google Benchmark binaries, one per bench/bench_*.cpp (Debian: libbenchmark-dev).
# Built only with -DSURFCTL_BUILD_BENCHMARKS=ON; run e.g.
#   ./bench/bench_plant --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
file(GLOB SURFCTL_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${SURFCTL_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE surfctl::surfctl benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SURFCTL_DATA_DIR="${PROJECT_SOURCE_DIR}/python/surfctl/data")
endforeach()
