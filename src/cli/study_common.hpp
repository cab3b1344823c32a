// balsim — internal to the CLI: what `balsim montecarlo` and `balsim envelope` share: loading a
// vehicle file with its dispersions, the integrator options, and running the plot script.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "balsim/sim/simulation.hpp"
#include "balsim/studies/dispersion.hpp"

namespace balsim::cli {

struct StudyInput {
  std::string vehicle, dispersions;  ///< paths; dispersions "" → the vehicle file's section
  std::string integrator = "erk";
  std::string accuracy = "dispersion";  ///< cvode/erk preset (integrators/accuracy.hpp)
  std::string erk_table = "cash-karp-6-4-5";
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
/// The integrator settings of every flight of a study (the options over the study defaults).
RunOptions study_run_options(const StudyInput& in);
/// Those settings as summary JSON (integrator, accuracy, table, rtol, atol, atol_groups).
nlohmann::json study_settings_json(const StudyInput& in, const RunOptions& run);

/// Reads and checks everything (InputError → exit 2 before anything is written).
LoadedStudy load_study(const StudyInput& in);

/// The plot script (default script_path("plot_footprint.py")).
std::string footprint_script(const StudyInput& in);

}  // namespace balsim::cli
