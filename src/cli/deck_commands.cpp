// balsim — `deck_commands` command(s): registered by register_deck_commands; not yet implemented
// in this build (no subcommand is added, so `balsim --help` does not list it).
#include "balsim/cli/commands.hpp"

namespace balsim::cli {
void register_deck_commands(CLI::App&, Commands&) {}
}  // namespace balsim::cli
