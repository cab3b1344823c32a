// balsim — Monte Carlo pipeline benchmark (`balsim montecarlo`, docs/dispersion.md).
//
//   mc/<vehicle>/rtol:<r>/threads:<T>   the whole per-sample pipeline of the runner
//       (draw_sample → apply_draw → SixDof → simulate without rows → samples.csv line) for
//       samples 0…N−1 of seed 1 on T threads (run_indices); items_per_second = samples/s
//       (wall clock: real time, since the work is on worker threads).
//   MPI: not a Google Benchmark (it needs mpirun); time the CLI instead:
//       time mpirun -np 2 --allow-run-as-root build/balsim montecarlo vehicles/robot9_dispersion.yaml \
//            -n 400 --threads 1 --no-plots -q --output-dir /tmp/mpi
//
//   bench_montecarlo --impact-error[=N]   the impact-point error of the study settings: for the
//       nominal and the first N (default 20) samples of vehicles/robot9_dispersion.yaml (seed 1),
//       |impact(rtol) − impact(rtol 1e-12, atol 1e-10)| for (rtol, atol) pairs from 1e-6 to 1e-9:
//       the largest and the mean over the samples [m], and the mean CPU time per flight [ms].
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/studies/montecarlo.hpp"

using namespace balsim;
using namespace balsim::studies;

namespace {

Study make_study(const std::string& name, double rtol) {
  const std::string path = std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + "_dispersion.yaml";
  Study s;
  s.nominal = load_vehicle_file(path).vehicle;
  s.spec = parse_dispersions(read_text_file(path), path, s.nominal);
  s.formulation_note = resolve_formulation(s.nominal, s.spec);
  s.run.cvode.rtol = rtol;
  s.run.cvode.atol = rtol / 100.0;
  s.seed = 1;
  return s;
}

void BM_mc(benchmark::State& state, const std::string& name, double rtol) {
  const Study s = make_study(name, rtol);
  const auto threads = static_cast<int>(state.range(0));
  const std::size_t n = 24;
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

int impact_error(int n) {
  const Study ref = make_study("robot9", 1e-12);
  std::printf("robot9_dispersion, seed 1, nominal + samples 0..%d; reference rtol 1e-12 atol 1e-10\n", n - 1);
  std::printf("%8s %8s %14s %14s %14s\n", "rtol", "atol", "max err [m]", "mean err [m]", "CPU ms/flight");
  std::vector<Vehicle> vs = {ref.nominal};
  for (int i = 0; i < n; ++i) vs.push_back(apply_draw(ref.spec, ref.nominal, draw_sample(ref.spec, ref.nominal, 1, i)));
  const FlightEngine re(ref.run, ref.nominal.launch.psi0_rad);
  std::vector<Outcome> truth;
  for (const auto& v : vs) truth.push_back(re.fly(v));
  for (const auto& [rtol, atol] : std::vector<std::pair<double, double>>{
           {1e-6, 1e-4}, {1e-6, 1e-8}, {1e-7, 1e-5}, {1e-8, 1e-6}, {1e-8, 1e-10}, {1e-9, 1e-11}}) {
    RunOptions o = ref.run;
    o.cvode.rtol = rtol;
    o.cvode.atol = atol;
    const FlightEngine e(o, ref.nominal.launch.psi0_rad);
    double mx = 0.0, sum = 0.0;
    const double t0 = thread_cpu_s();
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const Outcome a = e.fly(vs[k]);
      const double err = std::hypot(a.impact_x_m - truth[k].impact_x_m, a.impact_y_m - truth[k].impact_y_m);
      mx = std::max(mx, err);
      sum += err;
    }
    const double ms = 1e3 * (thread_cpu_s() - t0) / static_cast<double>(vs.size());
    std::printf("%8.0e %8.0e %14.4g %14.4g %14.2f\n", rtol, atol, mx, sum / static_cast<double>(vs.size()), ms);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--impact-error", 14) == 0)
      return impact_error(argv[i][14] == '=' ? std::atoi(argv[i] + 15) : 20);
  for (const char* v : {"robot9", "mk66"})
    for (double rtol : {1e-8, 1e-6})
      benchmark::RegisterBenchmark(("mc/" + std::string(v) + "/rtol:" + (rtol == 1e-8 ? "1e-8" : "1e-6")).c_str(),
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
