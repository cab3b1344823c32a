// `balsim run`: load, override, fly, write (atomically), print.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>

#include "balsim/balsim.hpp"
#include "balsim/cli/commands.hpp"
#include "option_checks.hpp"
#include "progress.hpp"
#include "balsim/error.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/integrators/integrator.hpp"
#include "balsim/io/kml.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/output_set.hpp"
#include "balsim/io/run_limits.hpp"
#include "balsim/legacy/tables.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/sim/error_estimate.hpp"
#include "balsim/sim/cases.hpp"
#include "balsim/sim/sanity.hpp"
#include "balsim/sim/simulation.hpp"
#include "run_checks.hpp"

namespace balsim::cli {

struct RunArgs {
  std::string vehicle;
  std::string integrator = "cvode";
  std::string method = "adams";
  std::string erk_table;  // --erk-table; "": ErkSettings' default
  std::optional<double> rtol, atol, dt_burn, dt_coast, sample_dt, t_stop;
  std::string accuracy;
  std::optional<long> max_steps, step_budget, event_rows;
  bool no_align = false;
  std::string formulation, attitude;
  std::string physics;  // --physics balsim|listing1983; "": the vehicle file's
  std::string output_dir;
  bool quiet = false;
  int tables = -1;     // --tables N (OUTPU tables 1..N); -1: the deck's NCOUT, else none
  std::string units;   // --units metric|imperial; "": the deck's NCOUT, else metric
  bool error_estimate = false;  // --error-estimate (src/sim/error_estimate.cpp)
  bool plots = false;           // --plots: trajectory.png, flight.png (src/cli/plot.cpp)
  std::string kml;              // --kml NAME.kml: DIR/NAME.kml (balsim/io/kml.hpp); "": none
};

namespace fs = std::filesystem;

namespace {

/// --kml: a plain file name ending in .kml (so never one of the set's own names), written inside
/// the output directory.
CLI::Validator kml_file_name() {
  return CLI::Validator(
      [](std::string& n) -> std::string {
        const bool plain = !n.empty() && n.find('/') == std::string::npos && n.front() != '.';
        if (!plain || n.size() <= 4 || n.compare(n.size() - 4, 4, ".kml") != 0)
          return "got '" + n + "'; expected a file name ending in .kml, without a directory (it is written "
                 "into the output directory with the run's other files)";
        return {};
      },
      "NAME.kml", "");
}

void add_run_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_option("vehicle", a.vehicle, "Vehicle file (.yaml) or 1983 BALSIM deck (.dat)")->required();
  cmd.add_option("--integrator", a.integrator,
                 "cvode (default: error-controlled reference) | erk (ARKODE explicit Runge-Kutta, error-controlled) |\n"
                 "rk4 (fixed step) | legacy (the 1983 main loop at DEL1/DEL2, docs/legacy.md); docs/integrators.md")
      ->check(CLI::IsMember({"cvode", "erk", "rk4", "legacy"}));
  cmd.add_option("--erk-table", a.erk_table,
                 "erk: the embedded Runge-Kutta table (default " + ErkSettings{}.table +
                     "; cash-karp-6-4-5 with --accuracy dispersion; docs/integrators.md)")
      ->check(CLI::IsMember(erk_table_names()));
  cmd.add_option("--method", a.method, "CVODE method: adams (fixed-point, default) | bdf (dense linear solver)")
      ->check(CLI::IsMember({"adams", "bdf"}));
  // Upper bounds: balsim/io/run_limits.hpp (beyond them CVODE's first step leaves every model).
  cmd.add_option("--rtol", a.rtol, "cvode/erk relative tolerance (default 1e-10, at most 0.1)")
      ->check(positive_at_most(kMaxRtol));
  cmd.add_option("--atol", a.atol, "cvode/erk absolute tolerance, SI units, every component (default 1e-8, at most 1)")
      ->check(positive_at_most(kMaxAtol));
  cmd.add_option("--accuracy", a.accuracy,
                 "cvode/erk tolerance preset: dispersion (impact error <= 1 m) | reference (position error <= 1 mm; "
                 "cvode's default) | extreme (<= 0.05 mm); --rtol/--atol override it (docs/integrators.md)")
      ->check(CLI::IsMember({"dispersion", "reference", "extreme"}));
  cmd.add_option("--max-steps", a.max_steps,
                 "cvode/erk: most steps between two output times (default 2000000, at most 1000000000)")
      ->check(number_range(1L, kMaxCvodeSteps));
  cmd.add_option("--step-budget", a.step_budget,
                 "cvode/erk: most steps of the whole flight (default 10000000, about 20 s; a normal flight takes\n"
                 "1e3-1e5): a diverging flight ends with status run_limit, exit 3, its trajectory kept")
      ->check(number_range(1, 1e9));
  cmd.add_option("--event-rows", a.event_rows, "most event rows of a flight (default 100000; status run_limit beyond)")
      ->check(number_range(1, 1e7));
  cmd.add_option("--dt-burn", a.dt_burn, "rk4 step while any motor burns [s] (DEL2; default from the vehicle file)")
      ->check(positive_number());
  cmd.add_option("--dt-coast", a.dt_coast, "rk4 step otherwise [s] (DEL1; default from the vehicle file)")
      ->check(positive_number());
  cmd.add_flag("--no-align", a.no_align,
               "rk4: let steps straddle ignition, burnout and thrust-table breakpoints (as BALSIM did)");
  cmd.add_option("--sample-dt", a.sample_dt, "output interval [s] (default from the vehicle file)")
      ->check(positive_number());
  cmd.add_option("--t-stop", a.t_stop, "time limit [s] (TSTOP; default from the vehicle file)")
      ->check(positive_number());
  cmd.add_option("--formulation", a.formulation, "general | axisymmetric | nonrolling (NOROL -1/0/1)")
      ->check(CLI::IsMember({"general", "axisymmetric", "nonrolling"}));
  cmd.add_option("--attitude", a.attitude, "quaternion (default) | euler (default with --integrator legacy)")
      ->check(CLI::IsMember({"quaternion", "euler"}));
  cmd.add_option("--physics", a.physics,
                 "balsim (default) | listing1983: the 1983 listing's physics switches (docs/legacy.md §5)")
      ->check(CLI::IsMember({"balsim", "listing1983"}));
  cmd.add_option("--output-dir", a.output_dir, "where to write the files (default out/<file stem>, e.g. out/robot9)");
  cmd.add_flag("-q,--quiet", a.quiet, "print nothing on success");
  cmd.add_option("--tables", a.tables,
                 "write tables 1..N (0-6) of the 1983 program's OUTPU to DIR/tables.txt, at the sample interval\n"
                 "(default: a deck's NCOUT = IJ gives N = J; YAML: none); docs/output-tables.md")
      ->check(number_range(0, 6));
  cmd.add_option("--units", a.units, "units of tables.txt and the summary table: metric | imperial\n"
                                     "(default: a deck's NCOUT >= 10 metric, else imperial; YAML: metric)")
      ->check(CLI::IsMember({"metric", "imperial"}));
  cmd.add_flag("--error-estimate", a.error_estimate,
               "rerun more accurately (cvode, erk: rtol/100, atol/100; rk4: dt/2, Richardson) and report every summary\n"
               "quantity with its estimated integration error (summary.json: {\"value\", \"error_estimate\"})");
  cmd.add_flag("--plots", a.plots,
               "also draw DIR/trajectory.png and DIR/flight.png (as `balsim plot DIR`; needs python3-matplotlib,\n"
               "whose absence is reported but does not fail the run)");
  cmd.add_option("--kml", a.kml,
                 "rotating WGS-84 Earth only (environment.earth: wgs84): also write DIR/NAME.kml, the trajectory,\n"
                 "launch site, apogee and impact point as KML 2.2 for Google Earth (docs/earth.md)")
      ->check(kml_file_name());
  cmd.footer(
      "Writes DIR/trajectory.csv (one row per sample and per event, units in the header),\n"
      "DIR/events.csv, DIR/summary.json (and DIR/tables.txt with --tables) and the summary table\n"
      "DIR/cases.csv. A file with `cases:` (or a deck with NFIN > 1) runs every case and writes\n"
      "each case's files to DIR/<case>/. Exit 0 ok, 2 bad input (nothing written),\n"
      "3 solver failure (the trajectory up to the failure is written, reason in summary.json).");
}

/// The command line's options as the library's FlyOptions (include/balsim/balsim.hpp).
FlyOptions fly_options(const RunArgs& a) {
  FlyOptions o;
  o.integrator = a.integrator;
  o.method = a.method;
  o.erk_table = a.erk_table;
  o.rtol = a.rtol;
  o.atol = a.atol;
  o.accuracy = a.accuracy;
  o.max_steps = a.max_steps;
  o.dt_burn = a.dt_burn;
  o.dt_coast = a.dt_coast;
  o.align = !a.no_align;
  o.sample_dt = a.sample_dt;
  o.t_stop = a.t_stop;
  o.formulation = a.formulation;
  o.attitude = a.attitude;
  o.physics = a.physics;
  o.step_budget = a.step_budget;
  o.event_rows = a.event_rows;
  return o;
}

/// The vehicle-file keys the command line replaces (for messages about their values).
OptionKeys option_keys(const RunArgs& a) {
  OptionKeys k;
  if (a.t_stop) k["simulation.t_stop_s"] = "--t-stop";
  if (a.sample_dt) k["simulation.sample_dt_s"] = "--sample-dt";
  if (a.dt_burn) k["simulation.dt_burn_s"] = "--dt-burn";
  if (a.dt_coast) k["simulation.dt_coast_s"] = "--dt-coast";
  if (!a.formulation.empty()) k["simulation.formulation"] = "--formulation";
  return k;
}

/// simulate(), with a model-range error that escapes it (it should not: the integrators end
/// such a run themselves) turned into a solver failure at the launch state: exit 3, reported.
FlightResult simulate_or_fail(const SixDof& sys, const RunOptions& opt) {
  try {
    return simulate(sys, opt);
  } catch (const std::domain_error& e) {
    FlightResult r;
    r.summary.status = "solver_failure";
    r.summary.message = std::string("a model's range was left and the integrator did not recover: ") + e.what();
    r.y_final = sys.initial_state();
    r.integration.t_final = 0.0;  // flights start at t = 0
    return r;
  }
}

/// How one case of a run is written and reported.
struct CaseOutput {
  std::string case_name;  ///< "" for the one case of a file without cases
  int tables = 0;         ///< OUTPU tables 1..tables to tables.txt
  UnitSystem units = UnitSystem::Metric;
  Progress* progress = nullptr;  ///< the progress line of a run of several cases (cleared before printing)
};

/// Flies one case (command-line overrides applied) and writes its files to `dir`; returns the
/// exit status (0 or 3) and the flight's summary.
int run_case(const RunArgs& a, const Vehicle& v, OutputSet& files, const fs::path& sub, const CaseOutput& out,
             FlightSummary& summary_out) {
  const fs::path dir = files.dir() / sub;
  const SixDof sys(v);  // validates

  const RunOptions opt = run_options(fly_options(a), v);
  FlightResult r = simulate_or_fail(sys, opt);
  if (const std::string bad = non_finite_summary_value(r.summary); !bad.empty() && !r.summary.failed()) {
    r.summary.status = "solver_failure";  // never exit 0 with a non-finite result
    r.summary.message = "the flight's " + bad + " is not a finite number (a model input far outside its range?)";
  }

  nlohmann::json j = run_summary_json(sys, fly_options(a), opt, r);  // + settings, failure
  std::optional<ErrorEstimateReport> est;
  if (a.error_estimate) {
    est = estimate_run_errors(sys, opt, r);
    apply_error_estimates(j, *est);
  }
  if (!out.case_name.empty()) j["case"] = out.case_name;
  files.write(sub / "trajectory.csv", trajectory_csv(r));
  files.write(sub / "events.csv", events_csv(r));
  files.write(sub / "summary.json", j.dump(2) + "\n");
  if (out.tables > 0 && !r.rows.empty()) files.write(sub / "tables.txt", tables_text(sys, r, out.tables, out.units, out.case_name));
  if (!a.kml.empty())
    files.write(sub / a.kml, trajectory_kml(v, r, out.case_name.empty() ? v.name : v.name + " (" + out.case_name + ")"));
  summary_out = r.summary;

  if (out.progress) out.progress->clear();
  if (r.summary.failed()) {
    std::cerr << "balsim: "
              << (r.summary.status == "model_range" ? "out of model range: "
                  : r.summary.status == "run_limit" ? "stopped: "
                                                    : "solver failure: ")
              << r.summary.message << "\n";
    const auto names = sys.layout().names();
    std::cerr << fmt::format("balsim: last good state at t = {:.17g} s:", r.integration.t_final);
    for (std::size_t i = 0; i < names.size() && i < r.y_final.size(); ++i)
      std::cerr << fmt::format(" {}={:.9g}", names[i], r.y_final[i]);
    std::cerr << "\n"
              << fmt::format("balsim: the trajectory up to t = {:.17g} s was written to ", r.integration.t_final) << dir.string()
              << "\n";
    return 3;
  }
  if (!a.quiet) {
    if (!out.case_name.empty()) std::cout << "case " << out.case_name << ":\n";
    std::cout << summary_text(v, r);
    if (est) std::cout << error_estimate_text(*est);
    std::cout << "  wrote " << (dir / "trajectory.csv").string() << ", events.csv, summary.json"
              << (out.tables > 0 ? ", tables.txt" : "") << (a.kml.empty() ? "" : ", " + a.kml) << "\n";
  }
  return 0;
}

/// All cases of the input (sim/cases.hpp): every case is converted and checked before the
/// first flies, so bad input writes nothing; then each flies, and the OUTAB summary table
/// goes to DIR/cases.csv (and, for several cases, to the terminal).
int cmd_run(const RunArgs& a) {
  if (a.error_estimate && a.integrator == "legacy")  // checked before anything flies or is written
    throw InputError("--error-estimate", "not available for the legacy integrator (use cvode, erk or rk4)");
  CaseSet set = load_cases(a.vehicle);
  const OptionKeys options = option_keys(a);
  std::set<std::string> warned;  // each warning once, however many cases share it
  for (RunCase& c : set.cases) {
    apply_fly_options(fly_options(a), c.vehicle);
    check_case(c, set.named, options);
    if (!a.kml.empty()) check_kml_earth(c.vehicle, a.vehicle, set.named ? c.name : "");
    for (const std::string& w : sanity_warnings(c.vehicle))  // at load time, before anything flies
      if (warned.insert(w).second)
        std::cerr << "balsim: warning: " << a.vehicle << (set.named ? " (case " + c.name + ")" : "") << ": " << w
                  << "\n";
  }
  CaseOutput out;
  out.tables = a.tables >= 0 ? a.tables : set.deck_ncout ? ncout_tables(*set.deck_ncout) : 0;
  out.units = !a.units.empty()  ? (a.units == "imperial" ? UnitSystem::Imperial : UnitSystem::Metric)
              : set.deck_ncout ? ncout_units(*set.deck_ncout)
                               : UnitSystem::Metric;
  const fs::path root = a.output_dir.empty() ? fs::path("out") / fs::path(a.vehicle).stem() : fs::path(a.output_dir);
  install_cleanup_handlers();
  OutputSet files(root);  // the whole run's files appear together (balsim/io/output_set.hpp)
  std::vector<CaseOutcome> outcomes;
  int status = 0;
  Progress progress("run", static_cast<long>(set.cases.size()), a.quiet || !set.named);
  out.progress = &progress;
  for (const RunCase& c : set.cases) {
    out.case_name = set.named ? c.name : "";
    progress.starting("case " + c.name);
    FlightSummary s;
    status = std::max(status, run_case(a, c.vehicle, files, set.named ? fs::path(c.name) : fs::path(), out, s));
    progress.done("case " + c.name);
    outcomes.push_back({c.name, s});
  }
  progress.finish();
  files.write("cases.csv", cases_csv(outcomes));
  files.commit();
  if (a.plots)  // after the commit: the plots read the files in place
    for (const RunCase& c : set.cases)
      if (const std::string why = plot_run_dir(set.named ? root / c.name : root); !why.empty())
        std::cerr << "balsim: plots not written: " << why << "\n";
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
