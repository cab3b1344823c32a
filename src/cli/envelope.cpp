// `balsim envelope`: maximum ground range over launch elevation (and azimuth with wind) and every
// failure mode alone; envelope.json and envelope.png (docs/dispersion.md, "Safety envelope").
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "balsim/cli/commands.hpp"
#include "option_checks.hpp"
#include "progress.hpp"
#include "balsim/error.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/output.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/envelope.hpp"
#include "balsim/studies/report.hpp"
#include "study_common.hpp"

namespace balsim::cli {

namespace fs = std::filesystem;
using namespace balsim::studies;

namespace {

struct EnvArgs {
  StudyInput in;
  EnvelopeOptions opt;
  std::string output_dir, footprint;
};

nlohmann::json case_json(const EnvelopeCase& c) {
  nlohmann::json j = outcome_json(c.outcome);
  j["name"] = c.name;
  j["elevation_deg"] = c.elevation_deg;
  j["launch_azimuth_deg"] = c.azimuth_deg;
  return j;
}

int cmd_envelope(const EnvArgs& a) {
  const std::string text = read_text_file(a.in.vehicle);
  const Vehicle v = parse_vehicle_file(text, a.in.vehicle, fs::path(a.in.vehicle).parent_path().string()).vehicle;
  if (!(a.opt.elevation_lo_deg < a.opt.elevation_hi_deg && a.opt.elevation_lo_deg > 0 && a.opt.elevation_hi_deg < 90))
    throw InputError("--elevation-range", "expected 0 < low < high < 90 deg");
  const RunOptions run = study_run_options(a.in);
  const FlightEngine engine(run, v.launch.psi0_rad);
  EnvelopeOptions eo = a.opt;
  Progress progress("envelope", envelope_flights(v, eo), a.in.quiet);
  eo.on_flight = [&](int) { progress.done("flights"); };
  const Envelope env = find_envelope(v, engine, eo);
  progress.finish();
  const fs::path dir = a.output_dir.empty() ? fs::path("out") / (fs::path(a.in.vehicle).stem().string() + "_envelope")
                                            : fs::path(a.output_dir);
  nlohmann::json j;
  j["vehicle"] = a.in.vehicle;
  j["settings"] = study_settings_json(a.in, run);
  j["settings"]["elevation_range_deg"] = {a.opt.elevation_lo_deg, a.opt.elevation_hi_deg};
  j["settings"]["tolerance_deg"] = a.opt.tolerance_deg;
  j["settings"]["flights"] = env.flights;
  j["nominal"] = case_json(env.nominal);
  j["max_range"] = case_json(env.max_range);
  j["max_range"]["elevation_bracket_deg"] = {env.bracket_lo_deg, env.bracket_hi_deg};
  j["max_range"]["azimuth_searched"] = !v.wind.alt_m.empty();
  nlohmann::json f = nlohmann::json::array();
  for (const auto& c : env.failures) f.push_back(case_json(c));
  j["failure_modes"] = f;
  fs::create_directories(dir);
  write_file_atomic(dir / "envelope.json", j.dump(2) + "\n");
  if (!a.in.quiet) {
    std::cout << fmt::format("maximum ground range {:.1f} m at elevation {:.3f} deg (bracket [{:.3f}, {:.3f}]), "
                             "azimuth {:.2f} deg; {} flights\n",
                             env.max_range.outcome.ground_range_m, env.max_range.elevation_deg, env.bracket_lo_deg,
                             env.bracket_hi_deg, env.max_range.azimuth_deg, env.flights);
    std::cout << fmt::format("{:<44} {:>12} {:>12} {:>10}  {}\n", "case", "impact x [m]", "impact y [m]", "apogee [m]",
                             "status");
    for (const auto* c : {&env.nominal}) 
      std::cout << fmt::format("{:<44} {:>12.1f} {:>12.1f} {:>10.1f}  {}\n", c->name, c->outcome.impact_x_m,
                               c->outcome.impact_y_m, c->outcome.apogee_m, c->outcome.status);
    for (const auto& c : env.failures)
      std::cout << fmt::format("{:<44} {:>12.1f} {:>12.1f} {:>10.1f}  {}\n", c.name, c.outcome.impact_x_m,
                               c.outcome.impact_y_m, c.outcome.apogee_m, c.outcome.status);
  }
  if (!a.in.no_plots) {
    std::vector<std::string> args = {"envelope", dir.string()};
    if (!a.footprint.empty()) args.push_back(a.footprint);
    const std::string problem = run_python_script(a.in.python, footprint_script(a.in), args, dir, {"envelope.png"});
    if (!problem.empty()) {
      std::fprintf(stderr, "balsim: warning: no plot: %s\n", problem.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

void register_envelope(CLI::App& app, Commands& out) {
  auto a = std::make_shared<EnvArgs>();
  CLI::App* cmd = app.add_subcommand("envelope", "safety envelope: maximum range and every failure mode alone");
  add_study_options(*cmd, a->in);
  cmd->add_option("--elevation-low", a->opt.elevation_lo_deg, "lowest launch elevation searched [deg] (default 5)");
  cmd->add_option("--elevation-high", a->opt.elevation_hi_deg, "highest launch elevation searched [deg] (default 89)");
  cmd->add_option("--tolerance", a->opt.tolerance_deg, "final bracket of the maximum in elevation/azimuth [deg] (default 0.02)")
      ->check(positive_number());
  cmd->add_option("--output-dir", a->output_dir, "where to write (default out/<file stem>_envelope)");
  cmd->add_option("--footprint", a->footprint, "a montecarlo output directory whose impact points the plot shows");
  cmd->footer("Writes DIR/envelope.json and DIR/envelope.png. Exit 0 ok, 2 bad input, 1 other errors.");
  out.push_back({cmd, [a] { return cmd_envelope(*a); }});
}

}  // namespace balsim::cli
