// `balsim run`: load, override, fly, write (atomically), print.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "balsim/cli/commands.hpp"
#include "balsim/error.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/tables.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/error_estimate.hpp"
#include "balsim/sim/cases.hpp"
#include "balsim/sim/simulation.hpp"

namespace balsim::cli {

struct RunArgs {
  std::string vehicle;
  std::string integrator = "cvode";
  std::string method = "adams";
  std::optional<double> rtol, atol, dt_burn, dt_coast, sample_dt, t_stop;
  std::optional<long> max_steps;
  bool no_align = false;
  std::string formulation, attitude;
  std::string output_dir;
  bool quiet = false;
  int tables = -1;     // --tables N (OUTPU tables 1..N); -1: the deck's NCOUT, else none
  std::string units;   // --units metric|imperial; "": the deck's NCOUT, else metric
  bool error_estimate = false;  // --error-estimate (src/sim/error_estimate.cpp)
};

namespace fs = std::filesystem;

namespace {

void add_run_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_option("vehicle", a.vehicle, "Vehicle file (.yaml) or 1983 BALSIM deck (.dat)")->required();
  cmd.add_option("--integrator", a.integrator,
                 "cvode (default: error-controlled reference) | rk4 (fixed step) |\n"
                 "legacy (the 1983 main loop at DEL1/DEL2, docs/legacy.md)")
      ->check(CLI::IsMember({"cvode", "rk4", "legacy"}));
  cmd.add_option("--method", a.method, "CVODE method: adams (fixed-point, default) | bdf (dense linear solver)")
      ->check(CLI::IsMember({"adams", "bdf"}));
  cmd.add_option("--rtol", a.rtol, "CVODE relative tolerance (default 1e-10)")->check(CLI::PositiveNumber);
  cmd.add_option("--atol", a.atol, "CVODE absolute tolerance, SI units, every component (default 1e-8)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--max-steps", a.max_steps, "CVODE: most steps between two output times (default 2000000)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--dt-burn", a.dt_burn, "rk4 step while any motor burns [s] (DEL2; default from the vehicle file)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--dt-coast", a.dt_coast, "rk4 step otherwise [s] (DEL1; default from the vehicle file)")
      ->check(CLI::PositiveNumber);
  cmd.add_flag("--no-align", a.no_align,
               "rk4: let steps straddle ignition, burnout and thrust-table breakpoints (as BALSIM did)");
  cmd.add_option("--sample-dt", a.sample_dt, "output interval [s] (default from the vehicle file)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--t-stop", a.t_stop, "time limit [s] (TSTOP; default from the vehicle file)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--formulation", a.formulation, "general | axisymmetric | nonrolling (NOROL -1/0/1)")
      ->check(CLI::IsMember({"general", "axisymmetric", "nonrolling"}));
  cmd.add_option("--attitude", a.attitude, "quaternion (default) | euler")
      ->check(CLI::IsMember({"quaternion", "euler"}));
  cmd.add_option("--output-dir", a.output_dir, "where to write the files (default out/<file stem>, e.g. out/robot9)");
  cmd.add_flag("-q,--quiet", a.quiet, "print nothing on success");
  cmd.add_option("--tables", a.tables,
                 "write tables 1..N (0-6) of the 1983 program's OUTPU to DIR/tables.txt, at the sample interval\n"
                 "(default: a deck's NCOUT = IJ gives N = J; YAML: none); docs/output-tables.md")
      ->check(CLI::Range(0, 6));
  cmd.add_option("--units", a.units, "units of tables.txt and the summary table: metric | imperial\n"
                                     "(default: a deck's NCOUT >= 10 metric, else imperial; YAML: metric)")
      ->check(CLI::IsMember({"metric", "imperial"}));
  cmd.add_flag("--error-estimate", a.error_estimate,
               "rerun more accurately (cvode: rtol/100, atol/100; rk4: dt/2, Richardson) and report every summary\n"
               "quantity with its estimated integration error (summary.json: {\"value\", \"error_estimate\"})");
  cmd.footer(
      "Writes DIR/trajectory.csv (one row per sample and per event, units in the header),\n"
      "DIR/events.csv, DIR/summary.json (and DIR/tables.txt with --tables) and the summary table\n"
      "DIR/cases.csv. A file with `cases:` (or a deck with NFIN > 1) runs every case and writes\n"
      "each case's files to DIR/<case>/. Exit 0 ok, 2 bad input (nothing written),\n"
      "3 solver failure (the trajectory up to the failure is written, reason in summary.json).");
}

/// The command line's overrides of the vehicle file (applied to every case).
void apply_overrides(const RunArgs& a, Vehicle& v) {
  if (!a.formulation.empty())
    v.sim.formulation = a.formulation == "general"        ? Formulation::General
                        : a.formulation == "axisymmetric" ? Formulation::Axisymmetric
                                                          : Formulation::Nonrolling;
  if (!a.attitude.empty()) v.sim.attitude = a.attitude == "euler" ? AttitudeRep::Euler : AttitudeRep::Quaternion;
  if (a.t_stop) v.sim.t_stop_s = *a.t_stop;
  if (a.sample_dt) v.sim.sample_dt_s = *a.sample_dt;
  if (a.dt_burn) v.sim.dt_burn_s = *a.dt_burn;
  if (a.dt_coast) v.sim.dt_coast_s = *a.dt_coast;
}

/// How one case of a run is written and reported.
struct CaseOutput {
  std::string case_name;  ///< "" for the one case of a file without cases
  int tables = 0;         ///< OUTPU tables 1..tables to tables.txt
  UnitSystem units = UnitSystem::Metric;
};

/// Flies one case (command-line overrides applied) and writes its files to `dir`; returns the
/// exit status (0 or 3) and the flight's summary.
int run_case(const RunArgs& a, const Vehicle& v, const fs::path& dir, const CaseOutput& out,
             FlightSummary& summary_out) {
  const SixDof sys(v);  // validates

  RunOptions opt;
  opt.integrator = a.integrator == "rk4"      ? IntegratorKind::Rk4
                   : a.integrator == "legacy" ? IntegratorKind::Legacy
                                              : IntegratorKind::Cvode;
  opt.legacy.dt_burn = v.sim.dt_burn_s;  // legacy: DEL2, DEL1, DELPT of the vehicle (after overrides)
  opt.legacy.dt_coast = v.sim.dt_coast_s;
  opt.legacy.output_dt = v.sim.sample_dt_s;
  if (a.rtol) opt.cvode.rtol = *a.rtol;
  if (a.atol) opt.cvode.atol = *a.atol;
  if (a.max_steps) opt.cvode.max_steps = *a.max_steps;
  opt.cvode.method = a.method == "bdf" ? CvodeSettings::Method::Bdf : CvodeSettings::Method::Adams;
  opt.rk4.dt_burn = v.sim.dt_burn_s;
  opt.rk4.dt_coast = v.sim.dt_coast_s;
  opt.rk4.align = !a.no_align;
  opt.sample_dt = v.sim.sample_dt_s;

  const FlightResult r = simulate(sys, opt);

  nlohmann::json j = summary_json(v, r);
  nlohmann::json settings = {{"integrator", integrator_name(opt.integrator)},
                             {"formulation", v.sim.formulation == Formulation::General        ? "general"
                                             : v.sim.formulation == Formulation::Axisymmetric ? "axisymmetric"
                                                                                              : "nonrolling"},
                             {"attitude", v.sim.attitude == AttitudeRep::Quaternion ? "quaternion" : "euler"},
                             {"sample_dt_s", opt.sample_dt},
                             {"t_stop_s", v.sim.t_stop_s},
                             {"alt_stop_m", v.sim.alt_stop_m}};
  if (opt.integrator == IntegratorKind::Cvode) {
    settings["method"] = a.method;
    settings["rtol"] = opt.cvode.rtol;
    settings["atol"] = opt.cvode.atol;
  } else {
    settings["dt_burn_s"] = opt.rk4.dt_burn;
    settings["dt_coast_s"] = opt.rk4.dt_coast;
    settings["align_to_discontinuities"] = opt.integrator == IntegratorKind::Rk4 && opt.rk4.align;
  }
  j["settings"] = settings;
  j["integrator"] = integrator_name(opt.integrator);
  if (r.summary.listing_values)
    j["legacy_note"] = "range_m = final XI, apogee_m = largest ALT above sea level, max_mach, max_qbar_pa: the "
                       "1983 loop's own values, sampled at full steps (docs/legacy.md)";
  std::optional<ErrorEstimateReport> est;
  if (a.error_estimate) {
    est = estimate_run_errors(sys, opt, r);
    apply_error_estimates(j, *est);
  }
  if (r.summary.failed()) {
    nlohmann::json state;
    const auto names = sys.layout().names();
    for (std::size_t i = 0; i < names.size() && i < r.y_final.size(); ++i) state[names[i]] = r.y_final[i];
    j["failure"] = {{"t_s", r.integration.t_final}, {"reason", r.summary.message}, {"last_good_state", state}};
  }
  if (!out.case_name.empty()) j["case"] = out.case_name;
  write_file_atomic(dir / "trajectory.csv", trajectory_csv(r));
  write_file_atomic(dir / "events.csv", events_csv(r));
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");
  if (out.tables > 0) write_file_atomic(dir / "tables.txt", tables_text(sys, r, out.tables, out.units, out.case_name));
  summary_out = r.summary;

  if (r.summary.failed()) {
    std::cerr << "balsim: " << (r.summary.status == "model_range" ? "out of model range: " : "solver failure: ")
              << r.summary.message << "\n";
    const auto names = sys.layout().names();
    std::cerr << "balsim: last good state at t = " << r.integration.t_final << " s:";
    for (std::size_t i = 0; i < names.size() && i < r.y_final.size(); ++i)
      std::cerr << fmt::format(" {}={:.9g}", names[i], r.y_final[i]);
    std::cerr << "\n"
              << "balsim: the trajectory up to t = " << r.integration.t_final << " s was written to " << dir.string()
              << "\n";
    return 3;
  }
  if (!a.quiet) {
    if (!out.case_name.empty()) std::cout << "case " << out.case_name << ":\n";
    std::cout << summary_text(v, r);
    if (est) std::cout << error_estimate_text(*est);
    std::cout << "  wrote " << (dir / "trajectory.csv").string() << ", events.csv, summary.json"
              << (out.tables > 0 ? ", tables.txt" : "") << "\n";
  }
  return 0;
}

/// All cases of the input (sim/cases.hpp): every case is converted and checked before the
/// first flies, so bad input writes nothing; then each flies, and the OUTAB summary table
/// goes to DIR/cases.csv (and, for several cases, to the terminal).
int cmd_run(const RunArgs& a) {
  if (a.error_estimate && a.integrator == "legacy")  // checked before anything flies or is written
    throw InputError("--error-estimate", "not available for the legacy integrator (use cvode or rk4)");
  CaseSet set = load_cases(a.vehicle);
  for (RunCase& c : set.cases) {
    apply_overrides(a, c.vehicle);
    try {
      const SixDof check(c.vehicle);
    } catch (const InputError& e) {
      if (!set.named || !e.file().empty()) throw;
      throw InputError("case '" + c.name + "' (" + c.origin + ")", e.what());
    }
  }
  CaseOutput out;
  out.tables = a.tables >= 0 ? a.tables : set.deck_ncout ? ncout_tables(*set.deck_ncout) : 0;
  out.units = !a.units.empty()  ? (a.units == "imperial" ? UnitSystem::Imperial : UnitSystem::Metric)
              : set.deck_ncout ? ncout_units(*set.deck_ncout)
                               : UnitSystem::Metric;
  const fs::path root = a.output_dir.empty() ? fs::path("out") / fs::path(a.vehicle).stem() : fs::path(a.output_dir);
  std::vector<CaseOutcome> outcomes;
  int status = 0;
  for (const RunCase& c : set.cases) {
    out.case_name = set.named ? c.name : "";
    FlightSummary s;
    status = std::max(status, run_case(a, c.vehicle, set.named ? root / c.name : root, out, s));
    outcomes.push_back({c.name, s});
  }
  write_file_atomic(root / "cases.csv", cases_csv(outcomes));
  if (!a.quiet && set.named)
    std::cout << "\n" << outab_text(outcomes, out.units) << "  wrote " << (root / "cases.csv").string() << "\n";
  return status;
}

}  // namespace

void register_run(CLI::App& app, Commands& out) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Fly a vehicle (YAML file or 1983 deck); write trajectory, events, summary");
  add_run_options(*cmd, *args);
  out.push_back({cmd, [args] { return cmd_run(*args); }});
}

}  // namespace balsim::cli
