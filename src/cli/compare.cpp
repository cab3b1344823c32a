// balsim — `balsim compare VEHICLE|DECK`: the 1983 loop vs classic RK4 at the same steps vs a
// CVODE reference, with the attribution of the legacy error (legacy/legacy_compare.hpp,
// docs/legacy.md §4). Writes DIR/compare.json, DIR/compare.csv and DIR/compare.png (plotted by
// scripts/plot_compare.py with Debian's /usr/bin/python3 + matplotlib; without matplotlib the
// JSON and CSV are still written and the command says so).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "balsim/cli/commands.hpp"
#include "option_checks.hpp"
#include "balsim/error.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/legacy/legacy_compare.hpp"
#include "run_checks.hpp"

namespace balsim::cli {

namespace fs = std::filesystem;

namespace {

struct CompareArgs {
  std::string vehicle, output_dir;
  std::optional<double> dt_burn, dt_coast, sample_dt, t_stop, rtol;
  bool no_plot = false, quiet = false;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

/// Runs the plot script; returns a note for the terminal (empty when the PNG was written).
std::string plot(const fs::path& csv, const fs::path& png, const std::string& title) {
  const fs::path python = "/usr/bin/python3";
  const fs::path script = script_path("plot_compare.py");
  if (!fs::exists(python)) return "compare.png not written: /usr/bin/python3 is missing";
  if (!fs::exists(script)) return "compare.png not written: " + script.string() + " is missing";
  const std::string cmd = shell_quote(python.string()) + " " + shell_quote(script.string()) + " " +
                          shell_quote(csv.string()) + " " + shell_quote(png.string()) + " " + shell_quote(title) +
                          " 2>/dev/null";
  const int st = std::system(cmd.c_str());
  const int code = st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (code == 0) return {};
  if (code == 3) return "compare.png not written: python3-matplotlib is missing (apt-get install python3-matplotlib)";
  return "compare.png not written: " + script.string() + " failed (exit " + std::to_string(code) + ")";
}

int cmd_compare(const CompareArgs& a) {
  Vehicle v = load_vehicle(a.vehicle);
  if (a.t_stop) v.sim.t_stop_s = *a.t_stop;
  const SixDof sys(v);  // validates
  CompareOptions o;
  if (a.dt_burn) o.dt_burn = *a.dt_burn;
  if (a.dt_coast) o.dt_coast = *a.dt_coast;
  if (a.sample_dt) o.sample_dt = *a.sample_dt;
  if (a.rtol) o.ref_rtol = *a.rtol;
  SimulationSpec limits = v.sim;  // the run limits (balsim/io/run_limits.hpp) on the options' values
  if (a.dt_burn) limits.dt_burn_s = *a.dt_burn;
  if (a.dt_coast) limits.dt_coast_s = *a.dt_coast;
  if (a.sample_dt) limits.sample_dt_s = *a.sample_dt;
  check_option_limits(limits, {{"simulation.t_stop_s", "--t-stop"}, {"simulation.dt_burn_s", "--dt-burn"},
                               {"simulation.dt_coast_s", "--dt-coast"}, {"simulation.sample_dt_s", "--sample-dt"}});
  const LegacyComparison c = compare_legacy(sys, o);

  const fs::path dir = a.output_dir.empty() ? fs::path("out") / fs::path(a.vehicle).stem() / "compare" : fs::path(a.output_dir);
  write_file_atomic(dir / "compare.json", comparison_json(c).dump(2) + "\n");
  write_file_atomic(dir / "compare.csv", comparison_csv(c));
  std::string note;
  if (!a.no_plot) note = plot(dir / "compare.csv", dir / "compare.png", "balsim compare: " + v.name);
  if (!a.quiet) {
    std::cout << comparison_text(c);
    std::cout << "  wrote " << (dir / "compare.json").string() << ", compare.csv"
              << (a.no_plot || !note.empty() ? "" : ", compare.png") << "\n";
  }
  if (!note.empty()) std::cerr << "balsim: " << note << "\n";
  return 0;
}

}  // namespace

void register_compare(CLI::App& app, Commands& out) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Legacy 1983 loop vs classic RK4 at the same steps vs a CVODE reference; attribute the error");
  cmd->add_option("vehicle", a->vehicle, "Vehicle file (.yaml) or 1983 BALSIM deck (.dat)")->required();
  cmd->add_option("--dt-burn", a->dt_burn, "DEL2 [s] (default from the vehicle file)")->check(positive_number());
  cmd->add_option("--dt-coast", a->dt_coast, "DEL1 [s] (default from the vehicle file)")->check(positive_number());
  cmd->add_option("--sample-dt", a->sample_dt, "DELPT, the output interval [s] (default from the vehicle file)")
      ->check(positive_number());
  cmd->add_option("--t-stop", a->t_stop, "TSTOP [s] (default from the vehicle file)")->check(positive_number());
  cmd->add_option("--rtol", a->rtol, "relative tolerance of the CVODE reference (default 1e-12)")
      ->check(positive_number());
  cmd->add_option("--output-dir", a->output_dir, "where to write (default out/<file stem>/compare)");
  cmd->add_flag("--no-plot", a->no_plot, "do not write compare.png");
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  cmd->footer(
      "Writes DIR/compare.json (every run's summary, its difference from the reference, the attribution\n"
      "a1+a2+b+c+d+e = legacy - reference for every quantity, the largest trajectory deviations),\n"
      "DIR/compare.csv (position/velocity differences on the legacy output grid) and DIR/compare.png.\n"
      "Method: docs/legacy.md. Exit 0 ok, 2 bad input (nothing written), 1 a run or a file failed.");
  out.push_back({cmd, [a] { return cmd_compare(*a); }});
}

}  // namespace balsim::cli
