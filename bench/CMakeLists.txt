# balsim benchmarks (Google Benchmark). Built only when find_package(benchmark) succeeds
# (Debian: libbenchmark-dev). Not a test: nothing here is registered with ctest.
#   build/bench/bench_balsim                       all benchmarks
#   build/bench/bench_balsim --benchmark_filter=rhs/
#   build/bench/bench_balsim --one-flight=robot9:1e-10   one flight + stats (for callgrind)
add_executable(bench_balsim bench_balsim.cpp)
target_link_libraries(bench_balsim PRIVATE balsim_core benchmark::benchmark)
target_compile_definitions(bench_balsim PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Samples per second of the whole `balsim montecarlo` pipeline (1 and 2 threads), and the
# impact-point error of the study settings:  build/bench/bench_montecarlo --impact-error
add_executable(bench_montecarlo bench_montecarlo.cpp)
target_link_libraries(bench_montecarlo PRIVATE balsim_core benchmark::benchmark)
target_compile_definitions(bench_montecarlo PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The accuracy/cost table behind `--accuracy` (docs/integrators.md):  build/bench/bench_accuracy
add_executable(bench_accuracy bench_accuracy.cpp)
target_link_libraries(bench_accuracy PRIVATE balsim_core)
target_compile_definitions(bench_accuracy PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Is ERK's coast step on robot9 a stability limit? (docs/integrators.md):  build/bench/bench_coast_stability
add_executable(bench_coast_stability bench_coast_stability.cpp)
target_link_libraries(bench_coast_stability PRIVATE balsim_core SUNDIALS::arkode Eigen3::Eigen)
target_compile_definitions(bench_coast_stability PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Do Mach-table kink events pay? steps, rhs, error-test failures, CPU, errors, observed order,
# with and without (docs/integrators.md):  build/bench/bench_kinks
add_executable(bench_kinks bench_kinks.cpp)
target_link_libraries(bench_kinks PRIVATE balsim_core)
target_compile_definitions(bench_kinks PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Does an implicit method (ARKStep DIRK, dense linear solver) remove ERK's coast floor on robot9?
# (docs/integrators.md):  build/bench/bench_implicit_coast
add_executable(bench_implicit_coast bench_implicit_coast.cpp)
target_include_directories(bench_implicit_coast PRIVATE ${CMAKE_SOURCE_DIR}/src/integrators)
target_link_libraries(bench_implicit_coast PRIVATE balsim_core SUNDIALS::arkode SUNDIALS::nvecserial Eigen3::Eigen)
target_compile_definitions(bench_implicit_coast PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The 1983 main loop per integrator pass (docs/performance.md §7):  build/bench/bench_legacy
add_executable(bench_legacy bench_legacy.cpp)
target_link_libraries(bench_legacy PRIVATE balsim_core benchmark::benchmark)
target_compile_definitions(bench_legacy PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# ERK at the dispersion level: controller settings and tables, work and impact error
# (docs/integrators.md):  build/bench/bench_erk_controller [--one-flight=robot9 …]
add_executable(bench_erk_controller bench_erk_controller.cpp)
target_link_libraries(bench_erk_controller PRIVATE balsim_core)
target_compile_definitions(bench_erk_controller PRIVATE BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
