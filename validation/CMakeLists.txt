# Validation programs. Each is a ctest test with label `validation`:
#   ctest --test-dir BUILD -L validation
# Outputs (markdown tables, JSON time histories for the plots) go to BUILD/validation/out;
# scripts/validation-report.sh turns them into validation/REPORT.md and the PNGs.
set(VALIDATION_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

add_executable(nesc_check nesc_check.cpp)
target_link_libraries(nesc_check PRIVATE balsim_core)
foreach(n 1 2 4 6)
  add_test(NAME validation_nesc_case0${n}
           COMMAND nesc_check --case ${n} --data ${CMAKE_CURRENT_SOURCE_DIR}/nesc --out ${VALIDATION_OUT})
  set_tests_properties(validation_nesc_case0${n} PROPERTIES LABELS validation TIMEOUT 120)
endforeach()
# Cases 1, 2, 6 flown on the rotating WGS-84 Earth directly (docs/earth.md).
foreach(n 1 2 6)
  add_test(NAME validation_nesc_case0${n}_wgs84
           COMMAND nesc_check --case ${n} --earth wgs84 --data ${CMAKE_CURRENT_SOURCE_DIR}/nesc --out ${VALIDATION_OUT})
  set_tests_properties(validation_nesc_case0${n}_wgs84 PROPERTIES LABELS validation TIMEOUT 120)
endforeach()

add_executable(epicyclic_check epicyclic_check.cpp)
target_link_libraries(epicyclic_check PRIVATE balsim_core)
add_test(NAME validation_epicyclic
         COMMAND epicyclic_check --vehicle ${CMAKE_CURRENT_SOURCE_DIR}/epicyclic/spinner.yaml --out ${VALIDATION_OUT})
set_tests_properties(validation_epicyclic PROPERTIES LABELS validation TIMEOUT 120)

add_executable(mk66_check mk66_check.cpp)
target_link_libraries(mk66_check PRIVATE balsim_core)
add_test(NAME validation_mk66
         COMMAND mk66_check --vehicle ${CMAKE_SOURCE_DIR}/vehicles/mk66.yaml --out ${VALIDATION_OUT})
set_tests_properties(validation_mk66 PROPERTIES LABELS validation TIMEOUT 120)
