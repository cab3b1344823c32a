// libFuzzer target: the YAML vehicle file with its cases (parse_vehicle_cases, the reader of
// `balsim run` for .yaml files). Thrust files are resolved in a directory that does not exist,
// so the target reads nothing but its input. Seeds: fuzz/corpus/yaml/.
#include <cstddef>
#include <cstdint>
#include <string>

#include "balsim/io/vehicle_yaml.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  balsim::fuzz::expect_input_error_only([&] {
    balsim::VehicleFile base;
    (void)balsim::parse_vehicle_cases(text, "fuzz.yaml", "/nonexistent-balsim-fuzz", base);
  });
  return 0;
}
