# balsim benchmarks (Google Benchmark). Built only when find_package(benchmark) succeeds
# (Debian: libbenchmark-dev). Not a test: nothing here is registered with ctest.

# balsim_bench(NAME [LIBRARY …]): bench/NAME.cpp linked with balsim_core and the libraries
# given, with BALSIM_SOURCE_DIR (the shipped vehicles and decks) defined.
function(balsim_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE balsim_core ${ARGN})
  target_compile_definitions(${name} PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

#   build/bench/bench_balsim                       all benchmarks
#   build/bench/bench_balsim --benchmark_filter=rhs/
#   build/bench/bench_balsim --one-flight=robot9:1e-10   one flight + stats (for callgrind)
balsim_bench(bench_balsim benchmark::benchmark)
# Samples per second of the whole `balsim montecarlo` pipeline (1 and 2 threads), and the
# impact-point error of the study settings:  build/bench/bench_montecarlo --impact-error
balsim_bench(bench_montecarlo benchmark::benchmark)
# The accuracy/cost table behind `--accuracy` (docs/integrators.md):  build/bench/bench_accuracy
balsim_bench(bench_accuracy)
# Is ERK's coast step on robot9 a stability limit? (docs/integrators.md):  build/bench/bench_coast_stability
balsim_bench(bench_coast_stability SUNDIALS::arkode Eigen3::Eigen)
# Do Mach-table kink events pay? steps, rhs, error-test failures, CPU, errors, observed order,
# with and without (docs/integrators.md):  build/bench/bench_kinks
balsim_bench(bench_kinks)
# Does an implicit method (ARKStep DIRK, dense linear solver) remove ERK's coast floor on robot9?
# (docs/integrators.md):  build/bench/bench_implicit_coast
balsim_bench(bench_implicit_coast SUNDIALS::arkode SUNDIALS::nvecserial Eigen3::Eigen)
target_include_directories(bench_implicit_coast PRIVATE ${CMAKE_SOURCE_DIR}/src/integrators)
# The 1983 main loop per integrator pass (docs/performance.md §7):  build/bench/bench_legacy
balsim_bench(bench_legacy benchmark::benchmark)
# ERK at the dispersion level: controller settings and tables, work and impact error
# (docs/integrators.md):  build/bench/bench_erk_controller [--one-flight=robot9 …]
balsim_bench(bench_erk_controller)
