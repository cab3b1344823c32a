# balsim benchmarks (Google Benchmark). Built only when find_package(benchmark) succeeds
# (Debian: libbenchmark-dev). Not a test: nothing here is registered with ctest.
#   build/bench/bench_balsim                       all benchmarks
#   build/bench/bench_balsim --benchmark_filter=rhs/
#   build/bench/bench_balsim --one-flight=robot9:1e-10   one flight + stats (for callgrind)
add_executable(bench_balsim bench_balsim.cpp)
target_link_libraries(bench_balsim PRIVATE balsim_core benchmark::benchmark)
target_compile_definitions(bench_balsim PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
