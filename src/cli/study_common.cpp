// balsim — shared CLI parts of the dispersion studies (see study_common.hpp).
#include "study_common.hpp"

#include <fmt/format.h>


#include "balsim/cli/commands.hpp"
#include "option_checks.hpp"
#include "balsim/error.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/montecarlo.hpp"

namespace balsim::cli {

namespace fs = std::filesystem;

void add_study_options(CLI::App& cmd, StudyInput& in) {
  cmd.add_option("vehicle", in.vehicle, "Vehicle file (.yaml), normally with a `dispersions:` section")->required();
  cmd.add_option("--dispersions", in.dispersions, "a YAML file whose `dispersions:` section is used instead");
  cmd.add_option("--integrator", in.integrator, "erk (default) | cvode | rk4")
      ->check(CLI::IsMember({"erk", "cvode", "rk4"}));
  cmd.add_option("--accuracy", in.accuracy,
                 "cvode/erk tolerance preset (default dispersion: impact error <= 1 m | reference | extreme; "
                 "docs/integrators.md)")
      ->check(CLI::IsMember({"dispersion", "reference", "extreme"}));
  cmd.add_option("--erk-table", in.erk_table, "erk: the embedded table (default cash-karp-6-4-5, docs/dispersion.md)")
      ->check(CLI::IsMember(erk_table_names()));
  cmd.add_option("--rtol", in.rtol, "cvode/erk relative tolerance (overrides --accuracy)")->check(positive_number());
  cmd.add_option("--atol", in.atol, "cvode/erk absolute tolerance, SI units, every component (overrides --accuracy)")
      ->check(positive_number());
  cmd.add_option("--dt-burn", in.dt_burn, "rk4 step while a motor burns [s]")->check(positive_number());
  cmd.add_option("--dt-coast", in.dt_coast, "rk4 step otherwise [s]")->check(positive_number());
  cmd.add_flag("--no-plots", in.no_plots, "do not run the plot script");
  cmd.add_option("--python", in.python, "Python with matplotlib (default /usr/bin/python3)");
  cmd.add_option("--plot-script", in.plot_script, "plot script (default scripts/plot_footprint.py of balsim's data directory)");
  cmd.add_flag("-q,--quiet", in.quiet, "no progress line and no summary");
}

LoadedStudy load_study(const StudyInput& in) {
  LoadedStudy s;
  const std::string text = read_text_file(in.vehicle);
  const VehicleFile f = parse_vehicle_file(text, in.vehicle, fs::path(in.vehicle).parent_path().string());
  if (!f.cases.empty())
    throw InputError(in.vehicle, f.cases[0].line, 1, "cases",
                     "a dispersion study flies the base vehicle; expected a file without `cases:`");
  s.nominal = f.vehicle;
  const std::string dtext = in.dispersions.empty() ? text : read_text_file(in.dispersions);
  s.spec = parse_dispersions(dtext, in.dispersions.empty() ? in.vehicle : in.dispersions, s.nominal);
  s.run = study_run_options(in);
  s.fingerprint = text + "\n--\n" + dtext + "\n--\n" + study_settings_json(in, s.run).dump() +
                  fmt::format(" dt_burn={:.17g} dt_coast={:.17g}", s.run.rk4.dt_burn, s.run.rk4.dt_coast);
  return s;
}

namespace {

studies::StudyIntegrator study_integrator(const StudyInput& in) {
  return {in.integrator, in.accuracy, in.erk_table, in.rtol, in.atol, in.dt_burn, in.dt_coast};
}

}  // namespace

RunOptions study_run_options(const StudyInput& in) { return studies::study_run_options(study_integrator(in)); }

nlohmann::json study_settings_json(const StudyInput& in, const RunOptions& run) {
  return studies::study_settings_json(study_integrator(in), run);
}

std::string footprint_script(const StudyInput& in) {
  return in.plot_script.empty() ? script_path("plot_footprint.py").string() : in.plot_script;
}

}  // namespace balsim::cli
