// balsim — ERK at the dispersion level (impact-point error ≤ 1 m): which step-size controller
// settings and embedded tables buy that accuracy cheapest (docs/integrators.md, "ERK's
// step-size controller").
//
//   bench_erk_controller [vehicle …]        (default robot9 mk66 crv7_bats)
//       every configuration below at rtol 1e-3, 3e-4, 1e-4, 3e-5, 1e-5 (atol = rtol × G, the
//       groups of the presets), against the reference flight (CVODE rtol = atol = 1e-13):
//       CSV vehicle,config,rtol,impact_err_m,steps,rhs_evals,etf,cpu_ms (median of 5 flights
//       without rows on one IntegratorSession)
//   bench_erk_controller --one-flight=robot9 [--repeat=N] [--config=NAME] [--rtol=R]
//       N flights of one configuration (default: the dispersion preset) without rows on one
//       session, with the median CPU time per flight; for callgrind:  valgrind --tool=callgrind --toggle-collect='balsim::simulate*' …
// Configurations: "default" (ARKODE 6.4's controller, Dormand–Prince 5(4)), one controller
// setting changed at a time (ERKStepSetAdaptivityMethod, SetSafetyFactor, SetErrorBias,
// SetMaxGrowth, SetMaxEFailGrowth), and other embedded tables with the default controller.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/session.hpp"
#include "flight_error.hpp"

using namespace balsim;
using namespace balsim::bench;

namespace {

struct Config {
  std::string name;
  ErkSettings erk;  ///< rtol and atol are set per row
};

std::vector<Config> configs() {
  std::vector<Config> c;
  const ErkSettings base;
  c.push_back({"default", base});
  const char* methods[] = {"pid", "pi", "i", "expgus", "impgus", "imexgus"};
  for (int k = 0; k <= 5; ++k) {
    Config x{std::string("adapt:") + methods[k], base};
    x.erk.adaptivity = k;
    c.push_back(x);
  }
  for (double v : {0.8, 0.9, 0.99}) {
    Config x{"safety:" + std::to_string(v).substr(0, 4), base};
    x.erk.safety = v;
    c.push_back(x);
  }
  for (double v : {1.0, 1.2, 2.0}) {
    Config x{"bias:" + std::to_string(v).substr(0, 3), base};
    x.erk.error_bias = v;
    c.push_back(x);
  }
  for (double v : {5.0, 10.0, 50.0}) {
    Config x{"growth:" + std::to_string(static_cast<int>(v)), base};
    x.erk.max_growth = v;
    c.push_back(x);
  }
  for (double v : {0.1, 0.6}) {
    Config x{"efail:" + std::to_string(v).substr(0, 3), base};
    x.erk.max_efail_growth = v;
    c.push_back(x);
  }
  for (const char* t : {"cash-karp-6-4-5", "fehlberg-6-4-5", "ark548l2sa-erk-8-4-5", "verner-8-5-6",
                        "bogacki-shampine-4-2-3", "zonneveld-5-3-4", "sayfy-aburub-6-3-4"}) {
    Config x{std::string("table:") + t, base};
    x.erk.table = t;
    c.push_back(x);
  }
  return c;
}

RunOptions options(const Config& c, double rtol) {
  RunOptions o;
  o.integrator = IntegratorKind::Erk;
  o.erk = c.erk;
  o.erk.rtol = rtol;
  o.erk.atol_groups = kToleranceGroupSizes.scaled(rtol);
  o.erk.atol = o.erk.atol_groups->position_m;
  return o;
}

const Config* find_config(const std::vector<Config>& all, const std::string& name) {
  for (const auto& c : all)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::string one, config = "default";
  int repeat = 1;
  double rtol = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--one-flight=", 0) == 0) one = a.substr(13);
    else if (a.rfind("--repeat=", 0) == 0) repeat = std::atoi(a.c_str() + 9);
    else if (a.rfind("--config=", 0) == 0) config = a.substr(9);
    else if (a.rfind("--rtol=", 0) == 0) rtol = std::atof(a.c_str() + 7);
    else names.push_back(a);
  }
  const std::vector<Config> all = configs();
  if (!one.empty()) {
    const Config* c = find_config(all, config);
    if (c == nullptr) {
      std::fprintf(stderr, "bench_erk_controller: no configuration '%s'\n", config.c_str());
      return 2;
    }
    const SixDof sys(shipped_vehicle(one));
    RunOptions o = options(*c, rtol > 0.0 ? rtol : accuracy_preset("dispersion")->erk_rtol);
    o.record_rows = false;
    IntegratorSession session;
    FlightResult r;
    std::vector<double> ms;
    for (int k = 0; k < repeat; ++k) {
      const double t0 = thread_cpu_s();
      r = simulate(sys, o, &session);
      ms.push_back(1e3 * (thread_cpu_s() - t0));
    }
    std::sort(ms.begin(), ms.end());
    const SolverStats& s = r.integration.stats;
    std::printf("%s %s rtol %g: status %s, %ld steps, %ld rhs, %ld etf, %ld g, %ld restarts, median %.3f ms\n",
                one.c_str(), c->name.c_str(), o.erk.rtol, r.summary.status.c_str(), s.steps, s.rhs_evals,
                s.error_test_failures, s.root_evals, s.restarts, ms[ms.size() / 2]);
    return 0;
  }
  if (names.empty()) names = {"robot9", "mk66", "crv7_bats"};
  std::printf("vehicle,config,rtol,impact_err_m,steps,rhs_evals,etf,cpu_ms\n");
  for (const auto& name : names) {
    const SixDof sys(shipped_vehicle(name));
    const FlightResult rr = reference_flight(sys);
    for (const Config& c : all)
      for (double r : {1e-3, 3e-4, 1e-4, 3e-5, 1e-5}) {
        RunOptions o = options(c, r);
        o.record_rows = false;  // counts of the flight that is timed (no samples: no dense output)
        const FlightResult f = simulate(sys, o);
        if (f.summary.status != "ok") {
          std::printf("%s,%s,%.0e,failed: %s\n", name.c_str(), c.name.c_str(), r, f.summary.status.c_str());
          continue;
        }
        IntegratorSession session;
        const SolverStats& s = f.integration.stats;
        std::printf("%s,%s,%.0e,%.3g,%ld,%ld,%ld,%.2f\n", name.c_str(), c.name.c_str(), r, impact_error(f, rr), s.steps,
                    s.rhs_evals, s.error_test_failures, median_cpu_ms(sys, o, session));
        std::fflush(stdout);
      }
  }
  return 0;
}
