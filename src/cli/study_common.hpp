// balsim — internal to the CLI: what `balsim montecarlo` and `balsim envelope` share: loading a
// vehicle file with its dispersions, the integrator options, and running the plot script.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "balsim/sim/simulation.hpp"
#include "balsim/studies/dispersion.hpp"

namespace balsim::cli {

struct StudyInput {
  std::string vehicle, dispersions;  ///< paths; dispersions "" → the vehicle file's section
  std::string integrator = "cvode";
  std::optional<double> rtol, atol, dt_burn, dt_coast;
  std::string python = "/usr/bin/python3", plot_script;
  bool no_plots = false, quiet = false;
};

void add_study_options(CLI::App& cmd, StudyInput& in);

struct LoadedStudy {
  Vehicle nominal;
  studies::DispersionSpec spec;
  RunOptions run;
  std::string fingerprint;  ///< vehicle text + dispersion text + integrator settings
};
/// Reads and checks everything (InputError → exit 2 before anything is written).
LoadedStudy load_study(const StudyInput& in);

/// The plot script (default script_path("plot_footprint.py")).
std::string footprint_script(const StudyInput& in);

}  // namespace balsim::cli
