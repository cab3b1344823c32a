// libFuzzer target: the 1983 card-image deck reader and its conversion to SI (parse_deck,
// deck_to_vehicle, deck_source_map). Seeds: fuzz/corpus/deck/ (the decks of tests/fixtures/).
#include <cstddef>
#include <cstdint>
#include <string>

#include "balsim/legacy/deck.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  balsim::fuzz::expect_input_error_only([&] {
    const balsim::Deck d = balsim::parse_deck(text, "fuzz.dat");
    (void)balsim::deck_source_map(d);
    (void)balsim::deck_to_vehicle(d);
  });
  return 0;
}
