// `balsim run`: load, override, fly, write (atomically), print.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "balsim/cli/commands.hpp"
#include "balsim/error.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/vehicle_loader.hpp"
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
};

namespace fs = std::filesystem;

namespace {

void add_run_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_option("vehicle", a.vehicle, "Vehicle file (.yaml) or 1983 BALSIM deck (.dat)")->required();
  cmd.add_option("--integrator", a.integrator, "cvode (default: error-controlled reference) | rk4 (fixed step)")
      ->check(CLI::IsMember({"cvode", "rk4"}));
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
  cmd.add_option("--output-dir", a.output_dir, "where to write the files (default out/<vehicle>)");
  cmd.add_flag("-q,--quiet", a.quiet, "print nothing on success");
  cmd.footer(
      "Writes DIR/trajectory.csv (one row per sample and per event, units in the header),\n"
      "DIR/events.csv and DIR/summary.json. Exit 0 ok, 2 bad input (nothing written),\n"
      "3 solver failure (the trajectory up to the failure is written, reason in summary.json).");
}

int cmd_run(const RunArgs& a) {
  Vehicle v = load_vehicle(a.vehicle);
  if (!a.formulation.empty())
    v.sim.formulation = a.formulation == "general"        ? Formulation::General
                        : a.formulation == "axisymmetric" ? Formulation::Axisymmetric
                                                          : Formulation::Nonrolling;
  if (!a.attitude.empty()) v.sim.attitude = a.attitude == "euler" ? AttitudeRep::Euler : AttitudeRep::Quaternion;
  if (a.t_stop) v.sim.t_stop_s = *a.t_stop;
  if (a.sample_dt) v.sim.sample_dt_s = *a.sample_dt;
  if (a.dt_burn) v.sim.dt_burn_s = *a.dt_burn;
  if (a.dt_coast) v.sim.dt_coast_s = *a.dt_coast;
  const SixDof sys(v);  // validates

  RunOptions opt;
  opt.integrator = a.integrator == "rk4" ? IntegratorKind::Rk4 : IntegratorKind::Cvode;
  if (a.rtol) opt.cvode.rtol = *a.rtol;
  if (a.atol) opt.cvode.atol = *a.atol;
  if (a.max_steps) opt.cvode.max_steps = *a.max_steps;
  opt.cvode.method = a.method == "bdf" ? CvodeSettings::Method::Bdf : CvodeSettings::Method::Adams;
  opt.rk4.dt_burn = v.sim.dt_burn_s;
  opt.rk4.dt_coast = v.sim.dt_coast_s;
  opt.rk4.align = !a.no_align;
  opt.sample_dt = v.sim.sample_dt_s;

  const FlightResult r = simulate(sys, opt);

  const fs::path dir = a.output_dir.empty() ? fs::path("out") / v.name : fs::path(a.output_dir);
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
    settings["align_to_discontinuities"] = opt.rk4.align;
  }
  j["settings"] = settings;
  j["integrator"] = integrator_name(opt.integrator);
  if (r.summary.status == "solver_failure") {
    nlohmann::json state;
    const auto names = sys.layout().names();
    for (std::size_t i = 0; i < names.size() && i < r.y_final.size(); ++i) state[names[i]] = r.y_final[i];
    j["failure"] = {{"t_s", r.integration.t_final}, {"reason", r.summary.message}, {"last_good_state", state}};
  }
  write_file_atomic(dir / "trajectory.csv", trajectory_csv(r));
  write_file_atomic(dir / "events.csv", events_csv(r));
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");

  if (r.summary.status == "solver_failure") {
    std::cerr << "balsim: solver failure: " << r.summary.message << "\n";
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
    std::cout << summary_text(v, r);
    std::cout << "  wrote " << (dir / "trajectory.csv").string() << ", events.csv, summary.json\n";
  }
  return 0;
}

}  // namespace

void register_run(CLI::App& app, Commands& out) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "Fly a vehicle (YAML file or 1983 deck); write trajectory, events, summary");
  add_run_options(*cmd, *args);
  out.push_back({cmd, [args] { return cmd_run(*args); }});
}

}  // namespace balsim::cli
