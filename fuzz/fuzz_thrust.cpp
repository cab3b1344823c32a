// libFuzzer target: the thrust-curve readers (RASP .eng and CSV). The first byte picks the
// reader (even: .eng, odd: CSV); the rest is the file. Seeds: fuzz/corpus/thrust/.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "balsim/io/rasp_eng.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  balsim::fuzz::expect_input_error_only([&] {
    if (data[0] % 2 == 0)
      (void)balsim::parse_rasp_eng(in, "fuzz.eng");
    else
      (void)balsim::parse_thrust_csv(in, "fuzz.csv");
  });
  return 0;
}
