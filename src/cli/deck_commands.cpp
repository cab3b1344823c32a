// balsim — `balsim import-deck DECK -o VEHICLE.yaml`: converts a 1983 BALSIM card-image deck
// (DRES SM 1081 A1.2; docs/deck-format.md) to a YAML vehicle file (docs/vehicle-format.md).
//
// The deck is read and converted completely (read_deck, deck_to_vehicle: every card, every
// field, validate()) before anything is written; a bad deck is an InputError (exit 2, the
// reader's message naming file, card, column and A1.2 item) and no file is created or touched.
// The YAML starts with the deck_provenance_comment block and is written atomically, so
// `balsim run VEHICLE.yaml` flies exactly what `balsim run DECK` flies (tests/test_legacy.cpp).
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "balsim/cli/commands.hpp"
#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/vehicle_yaml.hpp"

namespace balsim::cli {

namespace {

struct ImportArgs {
  std::string deck;
  std::string output;
  bool quiet = false;
};

int cmd_import_deck(const ImportArgs& a) {
  std::error_code ec;  // never replace the deck being read
  if (std::filesystem::equivalent(a.deck, a.output, ec))
    throw InputError("--output", "'" + a.output + "' is the deck being imported; expected a new file name "
                                 "for the YAML vehicle (e.g. " + std::filesystem::path(a.deck).stem().string() +
                                 ".yaml)");
  const Deck deck = read_deck(a.deck);         // card structure (InputError: card, column)
  const Vehicle v = deck_to_vehicle(deck);     // SI conversion + validate()
  std::ostringstream yaml;
  write_vehicle_yaml(v, yaml, deck_provenance_comment(deck, a.deck));
  // Check that what we write reads back (a writer bug must not leave a broken file behind).
  try {
    parse_vehicle_yaml(yaml.str(), a.output, std::filesystem::path(a.output).parent_path().string());
  } catch (const InputError& e) {  // not the user's fault: exit 1, nothing written
    throw std::runtime_error(std::string("internal: the converted vehicle does not read back: ") + e.what());
  }
  write_file_atomic(a.output, yaml.str());
  if (!a.quiet)
    std::cout << "balsim: " << a.deck << " (" << deck.cards << " cards, " << v.stages.size() << " stage"
              << (v.stages.size() == 1 ? "" : "s") << ", " << v.motor_types.size() << " motor type"
              << (v.motor_types.size() == 1 ? "" : "s") << ") -> " << a.output << "\n";
  return 0;
}

}  // namespace

void register_deck_commands(CLI::App& app, Commands& out) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand("import-deck", "Convert a 1983 BALSIM card-image deck to a YAML vehicle file");
  cmd->add_option("deck", args->deck, "The deck (card images, DRES SM 1081 A1.2; docs/deck-format.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "The YAML vehicle file to write (replaced atomically)")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->footer(
      "Units are converted to SI with exact factors (docs/deck-format.md §4); deck items the vehicle\n"
      "file has no place for are listed in the file's header comment. Exit 0 ok; 2 bad deck or\n"
      "arguments (message names the card and column; nothing is written); 1 the file could not be written.");
  out.push_back({cmd, [args] { return cmd_import_deck(*args); }});
}

}  // namespace balsim::cli
