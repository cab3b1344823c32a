# libFuzzer targets (clang only; -DBALSIM_FUZZ=ON): the YAML vehicle loader, the deck reader,
# the thrust readers. The library is compiled with -fsanitize=fuzzer-no-link (coverage for
# libFuzzer) by the top-level CMakeLists.txt; scripts/sanitize-and-fuzz.sh builds and runs them.
foreach(target fuzz_vehicle_yaml fuzz_deck fuzz_thrust)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE balsim_core)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
