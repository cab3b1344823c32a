// balsim — shared CLI parts of the dispersion studies (see study_common.hpp).
#include "study_common.hpp"

#include <fmt/format.h>


#include "balsim/cli/commands.hpp"
#include "balsim/error.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"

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
  cmd.add_option("--rtol", in.rtol, "cvode/erk relative tolerance (overrides --accuracy)")->check(CLI::PositiveNumber);
  cmd.add_option("--atol", in.atol, "cvode/erk absolute tolerance, SI units, every component (overrides --accuracy)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--dt-burn", in.dt_burn, "rk4 step while a motor burns [s]")->check(CLI::PositiveNumber);
  cmd.add_option("--dt-coast", in.dt_coast, "rk4 step otherwise [s]")->check(CLI::PositiveNumber);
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

RunOptions study_run_options(const StudyInput& in) {
  // Study defaults (docs/dispersion.md, "Integrator settings"): ERK (Cash–Karp 5(4)) at the
  // dispersion preset, whose impact error stays below 1 m on every shipped vehicle
  // (docs/integrators.md) and across dispersed samples (bench/bench_montecarlo --impact-error).
  RunOptions run;
  run.integrator = in.integrator == "rk4" ? IntegratorKind::Rk4 : in.integrator == "cvode" ? IntegratorKind::Cvode
                                                                                          : IntegratorKind::Erk;
  const AccuracyPreset* a = accuracy_preset(in.accuracy);
  if (!a) throw InputError("--accuracy", "got '" + in.accuracy + "'; expected " + accuracy_names());
  apply_accuracy(*a, run.cvode, run.erk);
  run.erk.table = in.erk_table;
  if (in.rtol) run.cvode.rtol = run.erk.rtol = *in.rtol;
  if (in.atol) {
    run.cvode.atol = run.erk.atol = *in.atol;
    run.cvode.atol_groups.reset();
    run.erk.atol_groups.reset();
  }
  validate_erk_settings(run.erk);
  if (in.dt_burn) run.rk4.dt_burn = *in.dt_burn;
  if (in.dt_coast) run.rk4.dt_coast = *in.dt_coast;
  return run;
}

nlohmann::json study_settings_json(const StudyInput& in, const RunOptions& run) {
  nlohmann::json j = {{"integrator", in.integrator}};
  if (run.integrator == IntegratorKind::Rk4) return j;
  const bool erk = run.integrator == IntegratorKind::Erk;
  const double rtol = erk ? run.erk.rtol : run.cvode.rtol, atol = erk ? run.erk.atol : run.cvode.atol;
  const auto& g = erk ? run.erk.atol_groups : run.cvode.atol_groups;
  if (!in.rtol && !in.atol) j["accuracy"] = in.accuracy;
  if (erk) j["table"] = run.erk.table;
  j["rtol"] = rtol;
  j["atol"] = atol;
  if (g && !g->is_uniform())
    j["atol_groups"] = {{"position_m", g->position_m}, {"velocity_mps", g->velocity_mps},
                        {"rate_radps", g->rate_radps}, {"attitude", g->attitude}, {"propellant_kg", g->propellant_kg}};
  return j;
}

std::string footprint_script(const StudyInput& in) {
  return in.plot_script.empty() ? script_path("plot_footprint.py").string() : in.plot_script;
}

}  // namespace balsim::cli
