# One Boost.Test executable per test_*.cpp file; each registered with ctest (test_sample_allocations
# among them: it replaces the global operator new of its own executable only).
file(GLOB BALSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${BALSIM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE balsim_core Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK BALSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BALSIM_BINARY="$<TARGET_FILE:balsim>")
  add_test(NAME ${name} COMMAND ${name} --log_level=test_suite --report_level=short
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES LABELS unit TIMEOUT 300)
endforeach()

# Install into a temporary prefix, build examples/cpp against it with find_package, run it and the
# installed CLI from outside the tree (tests/install_test.sh). Uses the already-built tree.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 300)
# `balsim montecarlo` under mpirun is tested when the CLI was built with MPI.
if(BALSIM_HAVE_MPI AND TARGET test_montecarlo_cli)
  target_compile_definitions(test_montecarlo_cli PRIVATE BALSIM_HAVE_MPI)
endif()
# test_erk_tables reads ARKODE's Butcher tables itself.
if(TARGET test_erk_tables)
  target_link_libraries(test_erk_tables PRIVATE SUNDIALS::arkode)
endif()
# test_integrator_session interposes SUNDIALS constructors to count them: the libraries' calls
# must resolve to the executable's definitions.
if(TARGET test_integrator_session)
  set_target_properties(test_integrator_session PROPERTIES ENABLE_EXPORTS ON)
  target_link_libraries(test_integrator_session PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial ${CMAKE_DL_LIBS})
endif()
# Tests of inputs and flights that once hung or crept for minutes: a hang must fail fast
# (each runs in well under a second now).
set_tests_properties(test_yaml_pathologies test_model_range_in_flight PROPERTIES TIMEOUT 30)
# `balsim run --kml` on the WGS-84 Earth: the document parsed with Debian's python3 (xml.etree),
# checked against the run's trajectory.csv and summary.json (tests/test_kml.py, ~1 s).
if(EXISTS /usr/bin/python3)
  add_test(NAME kml COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_kml.py -v)
  set_tests_properties(kml PROPERTIES LABELS cli TIMEOUT 120
    ENVIRONMENT "BALSIM_BINARY=$<TARGET_FILE:balsim>;BALSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()
# Whole flights under Valgrind's memcheck: the rhs builds its flight point without zeroing it
# (physics/no_init.hpp), so every member it reads must have been written first — memcheck
# reports any conditional jump or output that depends on an uninitialised byte, and exits 9.
# One flight per integrator path (CVODE, ERK, RK4, the legacy loop; ≈ 3 s each under memcheck).
# valgrind is in scripts/setup.sh's package list, so CI always has it.
find_program(BALSIM_VALGRIND valgrind)
if(BALSIM_VALGRIND)
  add_test(NAME memcheck_flights
           COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT; \
for a in 'vehicles/robot9.yaml --accuracy dispersion' 'vehicles/crv7_bats.yaml --integrator erk' \
'vehicles/mk66.yaml --integrator rk4' 'tests/fixtures/two_stage.dat --integrator legacy'; do \
echo \"== $a\"; ${BALSIM_VALGRIND} --tool=memcheck --error-exitcode=9 --track-origins=yes -q \
$<TARGET_FILE:balsim> run $a --output-dir $d/out -q; done"
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(memcheck_flights PROPERTIES LABELS unit TIMEOUT 300)
endif()
# The 1983 listing compiled with gfortran (validation/listing1983/balsim1983.f) against
# `balsim run DECK --integrator legacy --physics listing1983`: every summary quantity and every
# comparable trajectory column within 1e-9 relative (scripts/listing1983.sh, docs/legacy.md §7).
set(BALSIM_LISTING_DECKS "single_stage two_stage wind_atmos atmos_abs multi_motor burnout_inclusive")
add_test(NAME listing1983_parity
         COMMAND bash -c "for d in ${BALSIM_LISTING_DECKS}; do echo \"== $d\"; \
BALSIM=$<TARGET_FILE:balsim> LISTING_EXE=${CMAKE_CURRENT_BINARY_DIR}/balsim1983 \
bash ${CMAKE_SOURCE_DIR}/scripts/listing1983.sh ${CMAKE_SOURCE_DIR}/tests/fixtures/$d.dat \
${CMAKE_CURRENT_BINARY_DIR}/listing1983/$d || exit 1; done")
set_tests_properties(listing1983_parity PROPERTIES LABELS unit TIMEOUT 300)
# INTPL's forward-only search hint (INIG) cannot change a printout when the thrust table starts
# at 0 (docs/legacy.md §7): the listing with the hint reset before every call prints the same
# bytes on every fixture deck; on thrust_late_start.dat (a table from 0.012 s, which the listing
# accepts and balsim rejects) it must not — the check can see the hint act.
add_test(NAME listing1983_intpl_hint
         COMMAND bash -c "LISTING_EXE=${CMAKE_CURRENT_BINARY_DIR}/balsim1983 bash ${CMAKE_SOURCE_DIR}/scripts/listing1983.sh --hint $(for d in ${BALSIM_LISTING_DECKS}; do printf '%s ' ${CMAKE_SOURCE_DIR}/tests/fixtures/$d.dat; done) --differ ${CMAKE_SOURCE_DIR}/tests/fixtures/thrust_late_start.dat")
set_tests_properties(listing1983_intpl_hint PROPERTIES LABELS unit TIMEOUT 120)
# test_flight_allocations replaces operator new to count allocations; -rdynamic (ENABLE_EXPORTS)
# names the frames of BALSIM_ALLOC_TRACE=1's stacks.
if(TARGET test_flight_allocations)
  set_target_properties(test_flight_allocations PROPERTIES ENABLE_EXPORTS ON)
endif()
