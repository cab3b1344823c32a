// balsim benchmarks: cost of one rhs evaluation, of one complete
// flight (CVODE at several tolerances, RK4 at two step pairs), flights per second, memory
// per flight, and the split of a CVODE flight into rhs, event functions and CVODE's own work.
//
// Benchmark names
//   rhs/<vehicle>/<formulation>/<attitude>    one SixDof::rhs call [ns]. The inputs are the
//       exact (t, y, branch) of every rhs call CVODE made in that configuration's reference
//       flight (rtol 1e-10), replayed in order, so the mix of rail / burn / coast states is the
//       one the integrator really evaluates. Formulations a vehicle does not allow (SixDof
//       rejects nonrolling/axisymmetric for an asymmetric vehicle: robot9) are skipped with
//       the constructor's message.
//   rhs/<vehicle>:wgs84/file/quaternion       the same on the rotating WGS-84 Earth (50.27° N,
//       111.18° W, the file's formulation; docs/earth.md), its own reference flight
//   part/<model>/<vehicle>                    one call of a physics model on the same states
//   flight/cvode/<vehicle>[:<formulation>]/rtol:<r>    simulate(): one complete flight with the
//       trajectory table (sample_dt from the vehicle file), Adams, atol 1e-8 [µs]
//   flight/rk4/<vehicle>/dt:<dt_coast>,<dt_burn>       the same with RK4 (aligned); the pair
//       is (dt_coast, dt_burn) = (DEL1, DEL2) [s]
//   split/cvode/<vehicle>[:<formulation>]/rtol:<r>[/stock_kernels]   integrate_cvode without a
//       recorder; its reported time (thread CPU time, "manual_time") is the integration alone,
//       the counters split it (measured in the same iteration):
//       rhs_us (the flight's rhs calls replayed), g_us (its calls of the batched event
//       functions, Problem::g_all, replayed),
//       cvode_us = total − rhs − g (CVODE + the driver), cvode_ns_per_step.
// Counters (from one untimed flight before the timed loop; the runs are deterministic):
//   steps, rhs, etf (error-test failures), ncf, nni (nonlinear iterations), gevals, restarts,
//   allocs and alloc_bytes per flight (every malloc/calloc/realloc/memalign of the process,
//   SUNDIALS included: the malloc family is interposed below), peak_live_kB (largest heap in
//   use above the level at the flight's start), maxrss_MB (getrusage ru_maxrss of the whole
//   process so far), flights/s (items_per_second).
//
// One flight for profilers:  bench_balsim --one-flight=robot9 [--formulation=general]
//   [--rtol=1e-10 | --rk4=0.01,0.002 | --erk-dispersion [--unshared]] [--repeat=N]
//   [--no-recorder] [--no-rows] [--stock-kernels]
//   [--dump=FILE]   (FILE: every trajectory row, %.17g: for bitwise before/after comparisons)
//   --erk-dispersion: ERK at `--accuracy dispersion`; --unshared: ErkSettings::share_step_end
//   false; --no-rows: RunOptions::record_rows false (the solver time bench_accuracy measures)
//   valgrind --tool=callgrind --toggle-collect='balsim::integrate_cvode*'
//       build/bench/bench_balsim --one-flight=robot9 --no-recorder
// Instructions per rhs (callgrind, repeatable under load): bench_balsim --rhs-replay=robot9
//   [--passes=N] replays bm_rhs's states; scripts/rhs-instructions.sh divides Ir by the calls.
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <sys/resource.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numbers>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/error.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/cvode_integrator.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/integrators/rk4_integrator.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/physics/aerodynamics.hpp"
#include "balsim/physics/atmosphere.hpp"
#include "balsim/physics/us1976_upper.hpp"
#include "balsim/sim/simulation.hpp"

// ------------------------------------------------------------ counting allocator -------
// glibc exports its allocator as __libc_*; defining malloc & co. in the executable
// interposes them for every shared library too (libstdc++'s operator new, SUNDIALS).
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void __libc_free(void*);
void* __libc_memalign(size_t, size_t);
}

namespace {
struct AllocCounters {
  std::atomic<long> calls{0}, bytes{0}, live{0}, peak{0};
  void add(void* p, size_t requested) noexcept {
    if (p == nullptr) return;
    calls.fetch_add(1, std::memory_order_relaxed);
    bytes.fetch_add(static_cast<long>(requested), std::memory_order_relaxed);
    const long now = live.fetch_add(static_cast<long>(malloc_usable_size(p)), std::memory_order_relaxed) +
                     static_cast<long>(malloc_usable_size(p));
    long pk = peak.load(std::memory_order_relaxed);
    while (now > pk && !peak.compare_exchange_weak(pk, now, std::memory_order_relaxed)) {
    }
  }
  void sub(void* p) noexcept {
    if (p != nullptr) live.fetch_sub(static_cast<long>(malloc_usable_size(p)), std::memory_order_relaxed);
  }
};
AllocCounters g_alloc;
}  // namespace

extern "C" {
void* malloc(size_t n) {
  void* p = __libc_malloc(n);
  g_alloc.add(p, n);
  return p;
}
void* calloc(size_t k, size_t n) {
  void* p = __libc_calloc(k, n);
  g_alloc.add(p, k * n);
  return p;
}
void* realloc(void* old, size_t n) {
  g_alloc.sub(old);
  void* p = __libc_realloc(old, n);
  if (p == nullptr && old != nullptr && n != 0) {  // failed: the old block is still live
    g_alloc.live.fetch_add(static_cast<long>(malloc_usable_size(old)), std::memory_order_relaxed);
    return p;
  }
  g_alloc.add(p, n);
  return p;
}
void free(void* p) {
  g_alloc.sub(p);
  __libc_free(p);
}
void* memalign(size_t a, size_t n) {
  void* p = __libc_memalign(a, n);
  g_alloc.add(p, n);
  return p;
}
void* aligned_alloc(size_t a, size_t n) { return memalign(a, n); }
int posix_memalign(void** out, size_t a, size_t n) {
  void* p = memalign(a, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace {

using namespace balsim;

struct AllocSnapshot {
  long calls, bytes, live;
};
AllocSnapshot alloc_begin() {
  g_alloc.peak.store(g_alloc.live.load());
  return {g_alloc.calls.load(), g_alloc.bytes.load(), g_alloc.live.load()};
}

/// CPU time of this thread [s]: on a shared machine far steadier than wall time.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double maxrss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kB
}

// ------------------------------------------------------------ vehicles -----------------

const char* form_name(Formulation f) {
  switch (f) {
    case Formulation::General: return "general";
    case Formulation::Axisymmetric: return "axisymmetric";
    case Formulation::Nonrolling: return "nonrolling";
  }
  return "?";
}
const char* att_name(AttitudeRep a) { return a == AttitudeRep::Quaternion ? "quaternion" : "euler"; }

std::optional<Formulation> parse_form(const std::string& s) {
  if (s == "general") return Formulation::General;
  if (s == "axisymmetric") return Formulation::Axisymmetric;
  if (s == "nonrolling") return Formulation::Nonrolling;
  return std::nullopt;
}

const Vehicle& base_vehicle(const std::string& name) {
  static std::map<std::string, Vehicle> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml")).first;
  return it->second;
}

struct Config {
  std::string vehicle;
  std::optional<Formulation> form;  ///< empty: the vehicle file's
  AttitudeRep att = AttitudeRep::Quaternion;
  bool wgs84 = false;  ///< on the rotating WGS-84 Earth (50.27° N, 111.18° W) instead of the flat one
  std::string label() const {
    return form ? vehicle + ":" + form_name(*form) : vehicle;
  }
};

Vehicle make_vehicle(const Config& c) {
  Vehicle v = base_vehicle(c.vehicle);
  if (c.form) v.sim.formulation = *c.form;
  v.sim.attitude = c.att;
  if (c.wgs84) {
    v.earth.model = EarthModel::Wgs84;
    v.earth.latitude_rad = 50.27 * std::numbers::pi / 180.0;
    v.earth.longitude_rad = -111.18 * std::numbers::pi / 180.0;
  }
  return v;
}

// ------------------------------------------------------------ recorded calls -----------

/// Every rhs call of one integration: (t, branch, y), in call order.
struct RhsLog {
  std::size_t n = 0;
  std::vector<double> t, y;
  std::vector<Branch> b;
  std::size_t size() const { return t.size(); }
};

/// Forwards to a system and logs every rhs call (recording runs are not timed).
class RecordingSystem final : public OdeSystem {
 public:
  RecordingSystem(const OdeSystem& s, RhsLog& log) : s_(s), log_(log) { log_.n = s.size(); }
  std::size_t size() const override { return s_.size(); }
  void rhs(double t, ConstVec y, Vec ydot, const Branch& b) const override {
    log_.t.push_back(t);
    log_.b.push_back(b);
    log_.y.insert(log_.y.end(), y.begin(), y.end());
    s_.rhs(t, y, ydot, b);
  }
  void project(Vec y) const override { s_.project(y); }

 private:
  const OdeSystem& s_;
  RhsLog& log_;
};

/// Every call of the batched event functions (Problem::g_all, what the integrators call): (t, branch, y).
struct GLog {
  std::size_t n = 0;
  std::vector<double> t, y;
  std::vector<Branch> b;
};

struct Recorded {
  RhsLog rhs;
  GLog g;
  IntegrationResult res;
};

Recorded record_cvode(const SixDof& sys, const CvodeSettings& s) {
  Recorded r;
  RecordingSystem rs(sys, r.rhs);
  Problem p = make_problem(sys, 0.0);
  p.system = &rs;
  r.g.n = sys.size();
  GLog* log = &r.g;
  p.g_all = [orig = p.g_all, log](double t, ConstVec y, const Branch& b, Vec out) {
    log->t.push_back(t);
    log->b.push_back(b);
    log->y.insert(log->y.end(), y.begin(), y.end());
    orig(t, y, b, out);
  };
  r.res = integrate_cvode(p, s, {});
  return r;
}

/// CvodeSettings::stock_vector_kernels where the library has it (the bench also builds
/// against older trees, for before/after runs).
template <class S>
void set_stock_kernels(S& s, bool stock) {
  if constexpr (requires { s.stock_vector_kernels; }) s.stock_vector_kernels = stock;
}

CvodeSettings cvode_at(double rtol, bool stock = false) {
  CvodeSettings s;
  s.rtol = rtol;
  set_stock_kernels(s, stock);
  return s;
}

void set_stats(benchmark::State& st, const SolverStats& s) {
  st.counters["steps"] = static_cast<double>(s.steps);
  st.counters["rhs"] = static_cast<double>(s.rhs_evals);
  st.counters["etf"] = static_cast<double>(s.error_test_failures);
  st.counters["ncf"] = static_cast<double>(s.nonlinear_convergence_failures);
  st.counters["nni"] = static_cast<double>(s.nonlinear_iterations);
  st.counters["gevals_shared"] = static_cast<double>(s.shared_root_evals);
  st.counters["gevals"] = static_cast<double>(s.root_evals);
  st.counters["restarts"] = static_cast<double>(s.restarts);
}

// ------------------------------------------------------------ benchmarks ---------------

void bm_rhs(benchmark::State& st, Config c) {
  std::unique_ptr<SixDof> sys;
  try {
    sys = std::make_unique<SixDof>(make_vehicle(c));
  } catch (const InputError& e) {
    st.SkipWithError((std::string("not allowed for this vehicle: ") + e.what()).c_str());
    return;
  }
  const Recorded rec = record_cvode(*sys, cvode_at(1e-10));
  const RhsLog& L = rec.rhs;
  const std::size_t n = L.n, calls = L.size();
  std::vector<double> ydot(n);
  std::size_t k = 0;
  for (auto _ : st) {
    sys->rhs(L.t[k], ConstVec(&L.y[k * n], n), Vec(ydot), L.b[k]);
    benchmark::DoNotOptimize(ydot.data());
    benchmark::ClobberMemory();
    if (++k == calls) k = 0;
  }
  st.counters["states"] = static_cast<double>(calls);
}

/// Inputs of the physics models at every recorded rhs call of robot9's reference flight.
struct PartInputs {
  std::vector<FlightPoint> fp;
  std::vector<double> tb;
  std::vector<std::array<double, kMaxStages>> mp;
};

const PartInputs& part_inputs(const SixDof& sys, const std::string& name) {
  static std::map<std::string, PartInputs> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  PartInputs in;
  const Recorded rec = record_cvode(sys, cvode_at(1e-10));
  const RhsLog& L = rec.rhs;
  const auto& S = sys.layout();
  for (std::size_t k = 0; k < L.size(); ++k) {
    FlightPoint fp;
    const ConstVec y(&L.y[k * L.n], L.n);
    sys.evaluate(L.t[k], y, L.b[k], fp);
    in.fp.push_back(fp);
    in.tb.push_back(L.b[k].select(L.t[k]));
    std::array<double, kMaxStages> m{};
    for (std::size_t i = 0; i < S.n_stages; ++i) m[i] = std::max(0.0, y[S.m_prop + i]);
    in.mp.push_back(m);
  }
  return cache.emplace(name, std::move(in)).first->second;
}

enum class Part { Atmosphere, Gravity, Wind, Mass, Propulsion, Aero, Frames };

void bm_part(benchmark::State& st, std::string veh, Part part) {
  const Vehicle v = make_vehicle(Config{veh, std::nullopt, AttitudeRep::Quaternion});
  const SixDof sys(v);
  const Gravity grav(v.gravity);
  const Wind wind(v.wind);
  const Aerodynamics aero(v.aero);
  const PartInputs& in = part_inputs(sys, veh);
  const std::size_t calls = in.fp.size(), ns = sys.layout().n_stages;
  std::size_t k = 0;
  MassProperties mass;
  ThrustOutput thr;
  AeroOutput ao;
  std::array<double, kMaxStages> flow{};
  for (auto _ : st) {
    const FlightPoint& fp = in.fp[k];
    switch (part) {
      case Part::Atmosphere: {
        auto a = sys.atmosphere().at(fp.altitude_m);
        benchmark::DoNotOptimize(a);
        break;
      }
      case Part::Gravity: {
        double g = grav.at(fp.altitude_m);
        benchmark::DoNotOptimize(g);
        break;
      }
      case Part::Wind: {
        Vec3 w = wind.at_I(fp.altitude_m);
        benchmark::DoNotOptimize(w);
        break;
      }
      case Part::Mass:
        sys.mass_model().evaluate(std::span<const double>(in.mp[k].data(), ns),
                                  std::span<const double>(fp.flow_kgps.data(), ns), mass);
        benchmark::DoNotOptimize(mass);
        break;
      case Part::Propulsion:
        sys.propulsion().evaluate(in.tb[k], fp.t, fp.mass.cg_R, thr, std::span<double>(flow.data(), ns));
        benchmark::DoNotOptimize(thr);
        benchmark::DoNotOptimize(flow);
        break;
      case Part::Aero: {
        aero.evaluate(aero_input(fp), ao);
        benchmark::DoNotOptimize(ao);
        break;
      }
      case Part::Frames: {
        EulerAngles e = euler_from_dcm(fp.L_BI);
        benchmark::DoNotOptimize(e);
        break;
      }
    }
    benchmark::ClobberMemory();
    if (++k == calls) k = 0;
  }
}

/// Atmosphere::at (US1976, no deviations) over 1024 altitudes spread evenly in [lo, hi] m, in
/// turn; the upper model's table is built before the timing.
void bm_atmosphere_sweep(benchmark::State& st, double lo, double hi) {
  const Atmosphere atm{AtmosphereSpec{}};
  benchmark::DoNotOptimize(atm.at(hi));
  constexpr std::size_t n = 1024;
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) h[i] = lo + (hi - lo) * (static_cast<double>(i) + 0.5) / n;
  std::size_t k = 0;
  for (auto _ : st) {
    auto a = atm.at(h[k]);
    benchmark::DoNotOptimize(a);
    if (++k == n) k = 0;
  }
}

/// Building the US 1976 upper-atmosphere table (once per process, on the first query above 86 km).
void bm_upper_table_build(benchmark::State& st) {
  for (auto _ : st) {
    const us1976::UpperAtmosphere t;
    benchmark::DoNotOptimize(t.grid_m());
  }
}

struct FlightSpec {
  IntegratorKind kind = IntegratorKind::Cvode;
  double rtol = 1e-10;
  double dt_coast = 0.0, dt_burn = 0.0;
  bool stock = false;  ///< SUNDIALS' own vector kernels
  bool dispersion = false;  ///< erk: the `--accuracy dispersion` preset (Cash–Karp 5(4), rtol 1e-5 × G)
  bool share_step_end = true;  ///< erk: ErkSettings::share_step_end
};

RunOptions run_options(const FlightSpec& f) {
  RunOptions o;
  o.integrator = f.kind;
  o.cvode.rtol = f.rtol;
  set_stock_kernels(o.cvode, f.stock);
  o.rk4.dt_coast = f.dt_coast;
  o.rk4.dt_burn = f.dt_burn;
  if (f.dispersion) apply_accuracy(*accuracy_preset("dispersion"), o.cvode, o.erk);
  o.erk.share_step_end = f.share_step_end;
  return o;
}

void bm_flight(benchmark::State& st, Config c, FlightSpec f) {
  const SixDof sys(make_vehicle(c));
  const RunOptions opt = run_options(f);
  {
    const AllocSnapshot a0 = alloc_begin();
    const FlightResult r = simulate(sys, opt);
    st.counters["allocs"] = static_cast<double>(g_alloc.calls.load() - a0.calls);
    st.counters["alloc_bytes"] = static_cast<double>(g_alloc.bytes.load() - a0.bytes);
    st.counters["peak_live_kB"] = static_cast<double>(g_alloc.peak.load() - a0.live) / 1024.0;
    set_stats(st, r.integration.stats);
    st.counters["t_flight_s"] = r.summary.flight_time_s;
    if (r.summary.status != "ok") st.SkipWithError(("flight ended with " + r.summary.status).c_str());
  }
  for (auto _ : st) {
    FlightResult r = simulate(sys, opt);
    benchmark::DoNotOptimize(r);
  }
  st.SetItemsProcessed(st.iterations());
  st.counters["maxrss_MB"] = maxrss_mb();
}

void bm_split(benchmark::State& st, Config c, double rtol, bool stock) {
  const SixDof sys(make_vehicle(c));
  const CvodeSettings s = cvode_at(rtol, stock);
  const Problem p = make_problem(sys, 0.0);
  const Recorded rec = record_cvode(sys, s);
  set_stats(st, rec.res.stats);
  const RhsLog& L = rec.rhs;
  const GLog& G = rec.g;
  std::vector<double> ydot(L.n);
  double sum_total = 0, sum_rhs = 0, sum_g = 0;
  for (auto _ : st) {
    const double t0 = thread_cpu_s();
    IntegrationResult r = integrate_cvode(p, s, {});
    benchmark::DoNotOptimize(r);
    const double t1 = thread_cpu_s();
    for (std::size_t k = 0; k < L.size(); ++k) {
      sys.rhs(L.t[k], ConstVec(&L.y[k * L.n], L.n), Vec(ydot), L.b[k]);
      benchmark::DoNotOptimize(ydot.data());
      benchmark::ClobberMemory();
    }
    const double t2 = thread_cpu_s();
    std::vector<double> g(p.state_events.size());
    for (std::size_t k = 0; k < G.t.size(); ++k) {
      p.g_all(G.t[k], ConstVec(&G.y[k * G.n], G.n), G.b[k], Vec(g));
      benchmark::DoNotOptimize(g.data());
      benchmark::ClobberMemory();
    }
    const double t3 = thread_cpu_s();
    const double total = t1 - t0;
    st.SetIterationTime(total);
    sum_total += total;
    sum_rhs += t2 - t1;
    sum_g += t3 - t2;
  }
  const double it = static_cast<double>(st.iterations());
  const double total = sum_total / it, rhs = sum_rhs / it, g = sum_g / it;
  st.counters["rhs_us"] = rhs * 1e6;
  st.counters["g_us"] = g * 1e6;
  st.counters["cvode_us"] = (total - rhs - g) * 1e6;
  st.counters["cvode_ns_per_step"] = (total - rhs - g) * 1e9 / static_cast<double>(rec.res.stats.steps);
  st.counters["rhs_ns_per_call"] = rhs * 1e9 / static_cast<double>(L.size());
  st.counters["g_calls"] = static_cast<double>(G.t.size());
}

std::string fmt_g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

void register_all() {
  const std::vector<std::string> vehicles = {"mk66", "robot9", "crv7_bats"};
  for (const auto& v : vehicles)
    for (Formulation f : {Formulation::General, Formulation::Axisymmetric, Formulation::Nonrolling})
      for (AttitudeRep a : {AttitudeRep::Quaternion, AttitudeRep::Euler}) {
        const std::string name = "rhs/" + v + "/" + form_name(f) + "/" + att_name(a);
        benchmark::RegisterBenchmark(name.c_str(), bm_rhs, Config{v, f, a});
      }
  // The same replay on the WGS-84 Earth (the vehicle file's formulation): the cost of the
  // geodetic conversion, normal gravity and rotating-frame terms per rhs.
  for (const auto& v : vehicles) {
    const std::string name = "rhs/" + v + ":wgs84/file/quaternion";
    Config c{v, std::nullopt, AttitudeRep::Quaternion};
    c.wgs84 = true;
    benchmark::RegisterBenchmark(name.c_str(), bm_rhs, c);
  }
  const std::pair<const char*, Part> parts[] = {
      {"atmosphere", Part::Atmosphere}, {"gravity", Part::Gravity}, {"wind", Part::Wind},
      {"mass", Part::Mass},             {"propulsion", Part::Propulsion}, {"aero", Part::Aero},
      {"euler_from_dcm", Part::Frames}};
  for (const auto& v : vehicles)
    for (const auto& [pn, pk] : parts)
      benchmark::RegisterBenchmark(("part/" + std::string(pn) + "/" + v).c_str(), bm_part, v, pk);
  benchmark::RegisterBenchmark("atmosphere/us1976/layers:-5..86km", bm_atmosphere_sweep, -5000.0, 86000.0);
  benchmark::RegisterBenchmark("atmosphere/us1976/upper:86..1000km", bm_atmosphere_sweep, 86000.0, 1.0e6);
  benchmark::RegisterBenchmark("atmosphere/us1976/upper_table_build", bm_upper_table_build)->Unit(benchmark::kMillisecond);

  for (const auto& v : vehicles) {
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      FlightSpec f;
      f.rtol = rtol;
      benchmark::RegisterBenchmark(("flight/cvode/" + v + "/rtol:" + fmt_g(rtol)).c_str(), bm_flight,
                                   Config{v, std::nullopt, AttitudeRep::Quaternion}, f)
          ->Unit(benchmark::kMicrosecond);
    }
    for (auto [dc, db] : {std::pair{0.05, 0.01}, std::pair{0.01, 0.002}}) {
      FlightSpec f;
      f.kind = IntegratorKind::Rk4;
      f.dt_coast = dc;
      f.dt_burn = db;
      benchmark::RegisterBenchmark(("flight/rk4/" + v + "/dt:" + fmt_g(dc) + "," + fmt_g(db)).c_str(),
                                   bm_flight, Config{v, std::nullopt, AttitudeRep::Quaternion}, f)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  // ERK at the dispersion preset, with and without the step end's shared evaluation
  // (ErkSettings::share_step_end, docs/performance.md §10).
  for (const auto& v : vehicles)
    for (bool share : {true, false}) {
      FlightSpec f;
      f.kind = IntegratorKind::Erk;
      f.dispersion = true;
      f.share_step_end = share;
      benchmark::RegisterBenchmark(("flight/erk/" + v + "/dispersion" + (share ? "" : "/unshared")).c_str(),
                                   bm_flight, Config{v, std::nullopt, AttitudeRep::Quaternion}, f)
          ->Unit(benchmark::kMicrosecond);
    }
  // The spinning axisymmetric vehicles in every formulation they allow (rtol 1e-10).
  for (const char* v : {"mk66", "crv7_bats"})
    for (Formulation fm : {Formulation::General, Formulation::Axisymmetric, Formulation::Nonrolling}) {
      FlightSpec f;
      benchmark::RegisterBenchmark(("flight/cvode/" + std::string(v) + ":" + form_name(fm) + "/rtol:1e-10").c_str(),
                                   bm_flight, Config{v, fm, AttitudeRep::Quaternion}, f)
          ->Unit(benchmark::kMicrosecond);
    }
  for (const auto& v : vehicles)
    for (double rtol : {1e-8, 1e-10})
      for (bool stock : {false, true})
        benchmark::RegisterBenchmark(
            ("split/cvode/" + v + "/rtol:" + fmt_g(rtol) + (stock ? "/stock_kernels" : "")).c_str(), bm_split,
            Config{v, std::nullopt, AttitudeRep::Quaternion}, rtol, stock)
            ->UseManualTime()
            ->Unit(benchmark::kMicrosecond);
  for (const char* v : {"mk66", "crv7_bats"})
    benchmark::RegisterBenchmark(("split/cvode/" + std::string(v) + ":nonrolling/rtol:1e-10").c_str(), bm_split,
                                 Config{v, Formulation::Nonrolling, AttitudeRep::Quaternion}, 1e-10, false)
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
}

// ------------------------------------------------------------ --one-flight -------------

bool starts(const char* a, const char* p, const char** rest) {
  const std::size_t n = std::strlen(p);
  if (std::strncmp(a, p, n) != 0) return false;
  *rest = a + n;
  return true;
}

int one_flight(int argc, char** argv) {
  Config c{"robot9", std::nullopt, AttitudeRep::Quaternion};
  FlightSpec f;
  int repeat = 1;
  bool recorder = true;
  bool rows = true;  ///< --no-rows: RunOptions::record_rows = false (the benchmarks' solver time)
  std::string dump;  ///< file for the trajectory table (every row, %.17g), for bitwise comparisons
  for (int i = 1; i < argc; ++i) {
    const char* r = nullptr;
    if (starts(argv[i], "--one-flight=", &r)) c.vehicle = r;
    else if (starts(argv[i], "--formulation=", &r)) c.form = parse_form(r);
    else if (starts(argv[i], "--attitude=", &r)) c.att = std::strcmp(r, "euler") == 0 ? AttitudeRep::Euler : AttitudeRep::Quaternion;
    else if (starts(argv[i], "--rtol=", &r)) f.rtol = std::atof(r);
    else if (starts(argv[i], "--rk4=", &r)) {
      f.kind = IntegratorKind::Rk4;
      if (std::sscanf(r, "%lf,%lf", &f.dt_coast, &f.dt_burn) != 2) return 2;
    } else if (starts(argv[i], "--repeat=", &r)) repeat = std::atoi(r);
    else if (std::strcmp(argv[i], "--no-recorder") == 0) recorder = false;
    else if (std::strcmp(argv[i], "--stock-kernels") == 0) f.stock = true;
    else if (std::strcmp(argv[i], "--erk-dispersion") == 0) {
      f.kind = IntegratorKind::Erk;
      f.dispersion = true;
    } else if (std::strcmp(argv[i], "--unshared") == 0) f.share_step_end = false;
    else if (std::strcmp(argv[i], "--no-rows") == 0) rows = false;
    else if (starts(argv[i], "--dump=", &r)) dump = r;
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  const SixDof sys(make_vehicle(c));
  RunOptions opt = run_options(f);
  opt.record_rows = rows;
  IntegrationResult res;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < repeat; ++k) {
    if (recorder) {
      FlightResult fr = simulate(sys, opt);
      res = fr.integration;
      if (!dump.empty() && k == 0) {
        std::FILE* fo = std::fopen(dump.c_str(), "w");
        if (fo == nullptr) return 2;
        for (std::size_t i = 0; i < fr.rows.size(); ++i) {
          std::fprintf(fo, "%s", fr.row_event[i].c_str());
          for (double x : fr.rows[i]) std::fprintf(fo, " %.17g", x);
          std::fprintf(fo, "\n");
        }
        std::fclose(fo);
      }
    } else {
      const Problem p = make_problem(sys, 0.0);
      Rk4Settings rk = opt.rk4;
      res = f.kind == IntegratorKind::Cvode ? integrate_cvode(p, opt.cvode, {})
            : f.kind == IntegratorKind::Erk   ? integrate_erk(p, opt.erk, {})
                                              : integrate_rk4(p, rk, {});
    }
  }
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeat;
  const auto& s = res.stats;
  std::printf("%s %s: t_final %.6f s, %.1f us/flight, steps %ld, rhs %ld, etf %ld, ncf %ld, nni %ld, "
              "gevals %ld, restarts %ld\n",
              c.label().c_str(),
              f.kind == IntegratorKind::Cvode ? ("cvode rtol " + fmt_g(f.rtol)).c_str()
              : f.kind == IntegratorKind::Erk ? (f.share_step_end ? "erk dispersion" : "erk dispersion unshared")
                                              : "rk4",
              res.t_final, dt * 1e6, s.steps, s.rhs_evals, s.error_test_failures,
              s.nonlinear_convergence_failures, s.nonlinear_iterations, s.root_evals, s.restarts);
  std::printf("y_final:");
  for (double y : res.y_final) std::printf(" %.17g", y);
  std::printf("\n");
  return 0;
}

// ------------------------------------------------------------ --rhs-replay -------------

/// Replays every recorded rhs call `passes` times. noinline: the callgrind region
/// (--toggle-collect='*replay_rhs*'), so instructions / calls is the exact cost of one rhs.
[[gnu::noinline]] double replay_rhs(const SixDof& sys, const RhsLog& L, int passes) {
  std::vector<double> ydot(L.n);
  double sum = 0.0;
  for (int p = 0; p < passes; ++p)
    for (std::size_t k = 0; k < L.size(); ++k) {
      sys.rhs(L.t[k], ConstVec(&L.y[k * L.n], L.n), Vec(ydot), L.b[k]);
      sum += ydot[0];
    }
  return sum;
}

/// bench_balsim --rhs-replay=robot9 [--passes=N]: the states of bm_rhs (every rhs call of the
/// vehicle's CVODE flight at rtol 1e-10), each evaluated N times; prints the call count.
///   valgrind --tool=callgrind --toggle-collect='*replay_rhs*' build/bench/bench_balsim --rhs-replay=robot9
/// instructions per rhs = the collected Ir / calls (scripts/rhs-instructions.sh).
int rhs_replay(int argc, char** argv) {
  Config c{"robot9", std::nullopt, AttitudeRep::Quaternion};
  int passes = 1;
  for (int i = 1; i < argc; ++i) {
    const char* r = nullptr;
    if (starts(argv[i], "--rhs-replay=", &r)) c.vehicle = r;
    else if (starts(argv[i], "--passes=", &r)) passes = std::atoi(r);
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  const SixDof sys(make_vehicle(c));
  const Recorded rec = record_cvode(sys, cvode_at(1e-10));
  const double sum = replay_rhs(sys, rec.rhs, passes);
  std::printf("%s: rhs calls %zu (checksum %.17g)\n", c.vehicle.c_str(), rec.rhs.size() * passes, sum);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--one-flight", 12) == 0) return one_flight(argc, argv);
    if (std::strncmp(argv[i], "--rhs-replay", 12) == 0) return rhs_replay(argc, argv);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#if defined(__VERSION__)
  benchmark::AddCustomContext("compiler", __VERSION__);
#endif
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
