// balsim — the Monte Carlo runner (see include/balsim/studies/montecarlo.hpp).
#include "balsim/studies/montecarlo.hpp"

#include <fmt/format.h>

#include <atomic>
#include <charconv>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "balsim/error.hpp"
#include "balsim/integrators/accuracy.hpp"
#include "balsim/integrators/erk_integrator.hpp"

namespace balsim::studies {

namespace {

/// Appends `s` as the inside of a quoted CSV field: '"' doubled, line breaks as spaces.
void append_csv_quoted(std::string& out, const std::string& s) {
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
}

/// Splits one CSV line (quotes as format_sample_line writes them).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

std::string resolve_formulation(Vehicle& nominal, const DispersionSpec& spec) {
  if (nominal.sim.formulation == Formulation::General || !breaks_symmetry(spec)) return "";
  const char* was = nominal.sim.formulation == Formulation::Axisymmetric ? "axisymmetric" : "nonrolling";
  nominal.sim.formulation = Formulation::General;
  return fmt::format("the vehicle file's formulation '{}' needs an axisymmetric vehicle (SM 1081 A1.4.4) and the "
                     "dispersions break that symmetry; every sample and the nominal fly 'general' (2.3,16-17)",
                     was);
}

std::string samples_header(const Study& s) {
  std::string h = "sample,status";
  for (const auto& c : draw_columns(s.spec, s.nominal)) h.append(",").append(c);
  std::vector<std::string> names;
  for (const auto& st : s.nominal.stages) names.push_back(st.name);
  for (const auto& c : outcome_columns(names)) h.append(",").append(c);
  return h + ",reason";
}

void format_sample_line(std::string& line, std::uint64_t i, const Draw& d, const Outcome& o) {
  char buf[32];  // "{:.17g}" of a double needs at most 24 characters ("-2.2250738585072014e-308")
  const auto num = [&](double v) {
    const auto r = fmt::format_to_n(buf, sizeof buf, "{:.17g}", v);
    line.push_back(',');
    line.append(buf, r.out);
  };
  line.clear();  // keeps the capacity
  line.append(buf, std::to_chars(buf, buf + sizeof buf, i).ptr);
  line.push_back(',');
  line.append(o.status);
  for (double v : d.values) num(v);
  // The numbers of outcome_values(o), in its order, without building its vector.
  for (double v : {o.impact_x_m, o.impact_y_m, o.downrange_m, o.crossrange_m, o.ground_range_m, o.azimuth_deg,
                   o.apogee_m, o.flight_time_s, o.impact_speed_mps, o.max_mach, o.max_qbar_pa})
    num(v);
  for (double v : o.burnout_speed_mps) num(v);
  line.append(",\"");
  append_csv_quoted(line, o.reason);
  line.push_back('"');
}

void sample_line(const Study& s, const FlightEngine& engine, std::uint64_t i, SampleWorkspace& ws, Outcome& o,
                 std::string& line) {
  draw_sample(s.spec, s.nominal, s.seed, i, ws.draw);
  const auto invalid = [&](std::string reason) {
    o.clear();
    o.status = "invalid";
    o.reason = std::move(reason);
    o.burnout_speed_mps.assign(s.nominal.stages.size(), std::numeric_limits<double>::quiet_NaN());
  };
  try {
    engine.fly(ws.apply(s.spec, s.nominal), o);
  } catch (const InputError& e) {  // a drawn vehicle that is not valid: the sample's outcome
    invalid(std::string("the drawn vehicle is invalid: ") + e.what());
  } catch (const std::exception& e) {
    invalid(e.what());
  }
  format_sample_line(line, i, ws.draw, o);
}

Journal read_journal(const std::filesystem::path& path, const std::string& header, long samples) {
  Journal j;
  j.lines.assign(static_cast<std::size_t>(samples), "");
  std::ifstream f(path, std::ios::binary);
  if (!f) return j;
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0;
  bool first = true;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a last line cut short by a kill: dropped
    const std::string line = text.substr(pos, nl - pos);
    if (first) {
      if (line != header)
        throw InputError(path.string(), 1, 1, "",
                         "--resume: the header of the existing samples.csv differs from this study's; expected "
                         "the same vehicle, dispersions and outputs (or run without --resume)");
      first = false;
    } else {
      const std::size_t comma = line.find(',');
      char* end = nullptr;
      const unsigned long long i = std::strtoull(line.c_str(), &end, 10);
      if (comma == std::string::npos || end != line.c_str() + comma || i >= static_cast<unsigned long long>(samples))
        throw InputError(path.string(), 0, 0, "", "--resume: a line that is not a sample of this study: '" +
                                                      line.substr(0, 40) + "'");
      if (j.lines[i].empty()) ++j.present;
      j.lines[i] = line;
    }
    pos = nl + 1;
    j.valid_bytes = pos;
  }
  return j;
}

void run_indices(const Study& s, const std::vector<std::uint64_t>& indices, const RunnerOptions& o) {
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::pair<std::uint64_t, std::string>> done;
  std::vector<std::string> free_lines;  // lines already handed to on_line: their storage is reused
  std::exception_ptr error;
  int running = std::max(1, o.threads);
  const auto worker = [&] {
    try {
      const FlightEngine engine(s.run, s.nominal.launch.psi0_rad);  // one per thread
      SampleWorkspace ws(s.nominal);                        // likewise
      Outcome outcome;                                              // its storage reused
      std::string line;
      for (std::size_t k; (k = next.fetch_add(1)) < indices.size();) {
        sample_line(s, engine, indices[k], ws, outcome, line);
        const std::lock_guard<std::mutex> lock(m);
        done.emplace_back(indices[k], std::move(line));
        if (!free_lines.empty()) {
          line = std::move(free_lines.back());
          free_lines.pop_back();
        }
        cv.notify_one();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(m);
      if (!error) error = std::current_exception();
      next = indices.size();
    }
    const std::lock_guard<std::mutex> lock(m);
    --running;
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  const int n = std::max(1, o.threads);
  for (int t = 0; t < n; ++t) pool.emplace_back(worker);
  std::unique_lock<std::mutex> lock(m);
  while (true) {
    cv.wait_for(lock, std::chrono::milliseconds(o.poll ? 5 : 200), [&] { return !done.empty() || running == 0; });
    while (!done.empty()) {
      auto item = std::move(done.front());
      done.pop_front();
      lock.unlock();
      o.on_line(item.first, item.second);
      lock.lock();
      free_lines.push_back(std::move(item.second));
    }
    if (o.poll) {
      lock.unlock();
      o.poll();
      lock.lock();
    }
    if (running == 0 && done.empty()) break;
  }
  lock.unlock();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::size_t SampleTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw std::out_of_range("samples.csv has no column '" + name + "'");
}

SampleTable parse_samples(const std::string& text) {
  SampleTable t;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return t;
  t.columns = split_csv(line);
  const std::size_t st = t.column("status"), rs = t.column("reason");
  while (std::getline(in, line)) {
    const auto f = split_csv(line);
    if (f.size() != t.columns.size()) throw std::runtime_error("samples.csv: a line with the wrong number of fields");
    std::vector<double> v(f.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t c = 0; c < f.size(); ++c)
      if (c != st && c != rs) v[c] = std::strtod(f[c].c_str(), nullptr);
    t.values.push_back(std::move(v));
    t.status.push_back(f[st]);
    t.reason.push_back(f[rs]);
  }
  return t;
}

void check_something_dispersed(const DispersionSpec& spec) {
  if (spec.parameters.empty() && !spec.wind.active() && !spec.atmosphere.temperature_pct &&
      !spec.atmosphere.pressure_pct && spec.failures.empty())
    throw InputError(spec.source, 0, 0, "dispersions", "nothing is dispersed; expected parameters, wind, "
                                                       "atmosphere or failures");
}

std::string fly_samples(const Study& s, int threads) {
  std::vector<std::uint64_t> all(static_cast<std::size_t>(s.samples));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<std::string> lines(all.size());
  RunnerOptions o;
  o.threads = threads;
  o.on_line = [&](std::uint64_t i, const std::string& line) { lines[i] = line; };
  run_indices(s, all, o);
  std::string text = samples_header(s) + "\n";
  for (const auto& l : lines) text += l + "\n";
  return text;
}

RunOptions study_run_options(const StudyIntegrator& in) {
  // Study defaults (docs/dispersion.md, "Integrator settings"): ERK (Cash–Karp 5(4)) at the
  // dispersion preset, whose impact error stays below 1 m on every shipped vehicle
  // (docs/integrators.md) and across dispersed samples (bench/bench_montecarlo --impact-error).
  RunOptions run;
  run.integrator = in.integrator == "rk4" ? IntegratorKind::Rk4 : in.integrator == "cvode" ? IntegratorKind::Cvode
                                                                                          : IntegratorKind::Erk;
  const AccuracyPreset* a = accuracy_preset(in.accuracy);
  if (!a) throw InputError("accuracy", "got '" + in.accuracy + "'; expected " + accuracy_names());
  apply_accuracy(*a, run.cvode, run.erk);
  run.erk.table = in.erk_table;
  if (in.rtol) run.cvode.rtol = run.erk.rtol = *in.rtol;
  if (in.atol) {
    run.cvode.atol = run.erk.atol = *in.atol;
    run.cvode.atol_groups.reset();
    run.erk.atol_groups.reset();
  }
  validate_erk_settings(run.erk);
  if (in.dt_burn) run.rk4.dt_burn = *in.dt_burn;
  if (in.dt_coast) run.rk4.dt_coast = *in.dt_coast;
  return run;
}

nlohmann::json study_settings_json(const StudyIntegrator& in, const RunOptions& run) {
  nlohmann::json j = {{"integrator", in.integrator}};
  if (run.integrator == IntegratorKind::Rk4) return j;
  const bool erk = run.integrator == IntegratorKind::Erk;
  const double rtol = erk ? run.erk.rtol : run.cvode.rtol, atol = erk ? run.erk.atol : run.cvode.atol;
  const auto& g = erk ? run.erk.atol_groups : run.cvode.atol_groups;
  if (!in.rtol && !in.atol) j["accuracy"] = in.accuracy;
  if (erk) j["table"] = run.erk.table;
  j["rtol"] = rtol;
  j["atol"] = atol;
  if (g && !g->is_uniform())
    j["atol_groups"] = {{"position_m", g->position_m}, {"velocity_mps", g->velocity_mps},
                        {"rate_radps", g->rate_radps}, {"attitude", g->attitude}, {"propellant_kg", g->propellant_kg}};
  return j;
}

}  // namespace balsim::studies
