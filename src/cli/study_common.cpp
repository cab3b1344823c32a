// balsim — shared CLI parts of the dispersion studies (see study_common.hpp).
#include "study_common.hpp"

#include <fmt/format.h>


#include "balsim/cli/commands.hpp"
#include "option_checks.hpp"
#include "balsim/error.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/montecarlo.hpp"

namespace balsim::cli {

namespace fs = std::filesystem;

void add_study_options(CLI::App& cmd, StudyInput& in) {
  cmd.add_option("vehicle", in.vehicle, "Vehicle file (.yaml), normally with a `dispersions:` section")->required();
  cmd.add_option("--dispersions", in.dispersions, "a YAML file whose `dispersions:` section is used instead");
  cmd.add_option("--integrator", in.integrator, "cvode (default) | rk4")->check(CLI::IsMember({"cvode", "rk4"}));
  cmd.add_option("--rtol", in.rtol, "CVODE relative tolerance (default 1e-8: impact error < 1 m, docs/dispersion.md)")
      ->check(positive_number());
  cmd.add_option("--atol", in.atol, "CVODE absolute tolerance (default 1e-6)")->check(positive_number());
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
  s.run.integrator = in.integrator == "rk4" ? IntegratorKind::Rk4 : IntegratorKind::Cvode;
  s.run.cvode.rtol = in.rtol.value_or(studies::kStudyRtol);  // docs/dispersion.md, "Integrator settings"
  s.run.cvode.atol = in.atol.value_or(studies::kStudyAtol);
  if (in.dt_burn) s.run.rk4.dt_burn = *in.dt_burn;
  if (in.dt_coast) s.run.rk4.dt_coast = *in.dt_coast;
  s.fingerprint = text + "\n--\n" + dtext + "\n--\n" +
                  fmt::format("{} rtol={:.17g} atol={:.17g} dt_burn={:.17g} dt_coast={:.17g}", in.integrator,
                              s.run.cvode.rtol, s.run.cvode.atol, s.run.rk4.dt_burn, s.run.rk4.dt_coast);
  return s;
}

std::string footprint_script(const StudyInput& in) {
  return in.plot_script.empty() ? script_path("plot_footprint.py").string() : in.plot_script;
}

}  // namespace balsim::cli
