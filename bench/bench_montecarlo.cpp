// balsim — Monte Carlo pipeline benchmark (`balsim montecarlo`, docs/dispersion.md).
//
//   mc/<vehicle>/<settings>/threads:<T>   (settings: "default" = the study default, ERK Cash–Karp
//       at --accuracy dispersion; "cvode-rtol:1e-8" = the former default) the whole per-sample pipeline of the runner
//       (draw_sample → apply_draw → SixDof → simulate without rows → samples.csv line) for
//       samples 0…N−1 of seed 1 on T threads (run_indices); items_per_second = samples/s
//       (wall clock: real time, since the work is on worker threads).
//   MPI: not a Google Benchmark (it needs mpirun); time the CLI instead:
//       time mpirun -np 2 --allow-run-as-root build/balsim montecarlo vehicles/robot9_dispersion.yaml -n 400 --threads 1 --no-plots -q --output-dir /tmp/mpi
//
//   bench_montecarlo --impact-error[=N]   the impact-point error of study settings: for the
//       nominal and the first N (default 200) samples of vehicles/robot9_dispersion.yaml (seed 1),
//       |impact − impact(CVODE rtol 1e-12, atol 1e-12)|: the largest, the 99th percentile and the
//       mean over the samples [m], and the mean CPU time per flight [ms] — for the study default
//       (ERK Cash–Karp 5(4) at --accuracy dispersion), ERK Dormand–Prince 5(4) at the same
//       preset, CVODE at the preset, and the former default (CVODE rtol 1e-8, atol 1e-6).
//
//   bench_montecarlo --tolerance-sweep[=N]   the same error and CPU figures (N default 100) for
//       ERK Cash–Karp at rtol 1e-5, 3e-5, 1e-4 with the rate and attitude groups' absolute
//       tolerances scaled ×1, ×10, ×100, ×1000 over the presets' scales.
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <algorithm>

#include "balsim/integrators/accuracy.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/montecarlo.hpp"

using namespace balsim;
using namespace balsim::studies;

namespace {

/// The study default (src/cli/study_common.cpp): ERK Cash–Karp 5(4) at the dispersion preset.
RunOptions study_default() {
  RunOptions o;
  o.integrator = IntegratorKind::Erk;
  apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);
  o.erk.table = "cash-karp-6-4-5";
  return o;
}

Study make_study(const std::string& name, double rtol) {
  const std::string path = std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + "_dispersion.yaml";
  Study s;
  s.nominal = load_vehicle_file(path).vehicle;
  s.spec = parse_dispersions(read_text_file(path), path, s.nominal);
  s.formulation_note = resolve_formulation(s.nominal, s.spec);
  if (rtol > 0.0) {
    s.run.cvode.rtol = rtol;
    s.run.cvode.atol = rtol / 100.0;
  } else {
    s.run = study_default();  // rtol 0: the study default
  }
  s.seed = 1;
  return s;
}

void BM_mc(benchmark::State& state, const std::string& name, double rtol) {
  const Study s = make_study(name, rtol);
  const auto threads = static_cast<int>(state.range(0));
  const std::size_t n = 200;
  std::vector<std::uint64_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  std::size_t lines = 0;
  for (auto _ : state) {
    RunnerOptions o;
    o.threads = threads;
    o.on_line = [&](std::uint64_t, const std::string& l) { lines += l.size() > 0; };
    run_indices(s, idx, o);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["rtol"] = rtol;
}

/// CPU time of this thread [s] (the machine may be shared: wall time would measure the others).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The nominal and samples 0 … n−1 of robot9_dispersion (seed 1) and their impacts at CVODE
/// rtol = atol = 1e-12, the reference every setting is measured against.
struct Truth {
  Study ref;
  std::vector<Vehicle> vehicles;
  std::vector<Outcome> outcomes;
};

Truth make_truth(int n) {
  Truth t;
  t.ref = make_study("robot9", 1e-12);
  t.ref.run.cvode.atol = 1e-12;
  t.vehicles = {t.ref.nominal};
  for (int i = 0; i < n; ++i)
    t.vehicles.push_back(apply_draw(t.ref.spec, t.ref.nominal, draw_sample(t.ref.spec, t.ref.nominal, 1, i)));
  const FlightEngine re(t.ref.run, t.ref.nominal.launch.psi0_rad);
  for (const auto& v : t.vehicles) t.outcomes.push_back(re.fly(v));
  return t;
}

/// One row: the largest, 99th-percentile and mean impact error [m] of settings `o` over the
/// truth's flights, and the mean CPU time per flight [ms].
void error_row(const Truth& t, const std::string& label, const RunOptions& o) {
  const FlightEngine e(o, t.ref.nominal.launch.psi0_rad);
  std::vector<double> err;
  const double t0 = thread_cpu_s();
  for (std::size_t k = 0; k < t.vehicles.size(); ++k) {
    const Outcome a = e.fly(t.vehicles[k]);
    if (!a.ok() || !t.outcomes[k].ok()) continue;
    err.push_back(std::hypot(a.impact_x_m - t.outcomes[k].impact_x_m, a.impact_y_m - t.outcomes[k].impact_y_m));
  }
  const double ms = 1e3 * (thread_cpu_s() - t0) / static_cast<double>(t.vehicles.size());
  std::sort(err.begin(), err.end());
  double sum = 0.0;
  for (double x : err) sum += x;
  const double p99 = err[static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(err.size()))) - 1];
  std::printf("%-52s %10.4g %10.4g %10.4g %10.2f   (%zu ok)\n", label.c_str(), err.back(), p99,
              sum / static_cast<double>(err.size()), ms, err.size());
}

void header(int n) {
  std::printf("robot9_dispersion, seed 1, nominal + samples 0..%d; reference CVODE rtol 1e-12 atol 1e-12\n", n - 1);
  std::printf("%-52s %10s %10s %10s %10s\n", "settings", "max [m]", "p99 [m]", "mean [m]", "CPU ms");
}

int impact_error(int n) {
  const Truth t = make_truth(n);
  header(n);
  RunOptions dp = study_default();
  dp.erk.table = "dormand-prince-7-4-5";
  RunOptions cv = study_default();
  cv.integrator = IntegratorKind::Cvode;
  RunOptions old;
  old.cvode.rtol = 1e-8;
  old.cvode.atol = 1e-6;
  error_row(t, "erk cash-karp, --accuracy dispersion (default)", study_default());
  error_row(t, "erk dormand-prince, --accuracy dispersion", dp);
  error_row(t, "cvode, --accuracy dispersion", cv);
  error_row(t, "cvode rtol 1e-8 atol 1e-6 (former default)", old);
  return 0;
}

/// ERK Cash–Karp over rtol and over the absolute tolerances of the rate and attitude groups
/// (atol = rtol × the group scales, the rate and attitude scales multiplied by `f`): which
/// setting keeps every impact within 1 m at the least CPU.
int tolerance_sweep(int n) {
  const Truth t = make_truth(n);
  header(n);
  for (double rtol : {1e-5, 3e-5, 1e-4})
    for (double f : {1.0, 10.0, 100.0, 1000.0}) {
      RunOptions o = study_default();
      o.erk.rtol = rtol;
      AbsTolGroups g = kToleranceGroupSizes;
      g.rate_radps *= f;
      g.attitude *= f;
      o.erk.atol_groups = g.scaled(rtol);
      o.erk.atol = o.erk.atol_groups->position_m;
      char label[96];
      std::snprintf(label, sizeof label, "erk cash-karp rtol %.0e, rate/attitude scale x%g", rtol, f);
      error_row(t, label, o);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--impact-error", 14) == 0)
      return impact_error(argv[i][14] == '=' ? std::atoi(argv[i] + 15) : 200);
    else if (std::strncmp(argv[i], "--tolerance-sweep", 17) == 0)
      return tolerance_sweep(argv[i][17] == '=' ? std::atoi(argv[i] + 18) : 100);
  for (const char* v : {"robot9", "mk66"})
    for (double rtol : {0.0, 1e-8})
      benchmark::RegisterBenchmark(("mc/" + std::string(v) + "/" + (rtol == 0.0 ? "default" : "cvode-rtol:1e-8")).c_str(),
                                   [v, rtol](benchmark::State& st) { BM_mc(st, v, rtol); })
          ->Arg(1)
          ->Arg(2)
          ->ArgName("threads")
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
