// balsim — estimated integration error of one run (see include/balsim/sim/error_estimate.hpp).
#include "balsim/sim/error_estimate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "balsim/error.hpp"
#include "balsim/sim/convergence.hpp"  // kMinCheckRtol

namespace balsim {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kCheckRtolFactor = 100.0;

struct TopQuantity {
  const char* key;
  const char* label;
  const char* unit;
  std::function<std::optional<double>(const FlightSummary&)> get;
};

const std::vector<TopQuantity>& top_quantities() {
  using S = FlightSummary;
  static const std::vector<TopQuantity> q = {
      {"range_m", "range", "m", [](const S& s) { return std::optional<double>(s.range_m); }},
      {"cross_range_m", "cross range", "m", [](const S& s) { return std::optional<double>(s.cross_range_m); }},
      {"ground_range_m", "ground range", "m",
       [](const S& s) { return std::optional<double>(std::hypot(s.range_m, s.cross_range_m)); }},
      {"apogee_m", "apogee", "m", [](const S& s) { return std::optional<double>(s.apogee_m); }},
      {"apogee_above_launch_m", "apogee above launch", "m",
       [](const S& s) { return std::optional<double>(s.apogee_above_launch_m); }},
      {"apogee_time_s", "apogee time", "s", [](const S& s) { return std::optional<double>(s.apogee_time_s); }},
      {"flight_time_s", "flight time", "s", [](const S& s) { return std::optional<double>(s.flight_time_s); }},
      {"impact_speed_mps", "impact speed", "m/s", [](const S& s) { return std::optional<double>(s.impact_speed_mps); }},
      {"max_mach", "max Mach", "", [](const S& s) { return std::optional<double>(s.max_mach); }},
      {"max_mach_time_s", "max Mach time", "s", [](const S& s) { return std::optional<double>(s.max_mach_time_s); }},
      {"max_qbar_pa", "max dynamic pressure", "Pa", [](const S& s) { return std::optional<double>(s.max_qbar_pa); }},
      {"max_qbar_time_s", "max dyn. pressure time", "s",
       [](const S& s) { return std::optional<double>(s.max_qbar_time_s); }},
      {"liftoff_time_s", "liftoff time", "s", [](const S& s) { return s.liftoff_time_s; }},
      {"rail_exit_time_s", "rail exit time", "s", [](const S& s) { return s.rail_exit_time_s; }},
      {"rail_exit_speed_mps", "rail exit speed", "m/s", [](const S& s) { return s.rail_exit_speed_mps; }},
      {"final_mass_kg", "final mass", "kg", [](const S& s) { return std::optional<double>(s.final_mass_kg); }},
  };
  return q;
}

struct StageQuantity {
  const char* key;
  const char* label;
  const char* unit;
  std::optional<double> StageSummary::*member;
};

const std::vector<StageQuantity>& stage_quantities() {
  static const std::vector<StageQuantity> q = {
      {"burnout_time_s", "burnout time", "s", &StageSummary::burnout_time_s},
      {"burnout_speed_mps", "burnout speed", "m/s", &StageSummary::burnout_speed_mps},
      {"burnout_altitude_m", "burnout altitude", "m", &StageSummary::burnout_altitude_m},
      {"burnout_mach", "burnout Mach", "", &StageSummary::burnout_mach},
  };
  return q;
}

double estimate(double a, double b, double factor) { return estimate_from_difference(std::abs(a - b), a, factor); }

}  // namespace

double estimate_from_difference(double difference, double value, double factor) {
  return std::max(factor * difference, 4.0 * kEps * std::abs(value));
}

// The order assumed for Richardson: aligned rk4 keeps order 4 at the shipped vehicles' default
// steps (validation/convergence.md); unaligned steps straddle thrust-table kinks and jumps, order 1
// is the conservative choice (a jump in f gives a first-order error).
double richardson_order(bool aligned) { return aligned ? 4.0 : 1.0; }
double richardson_factor(bool aligned) {
  const double f = std::pow(2.0, richardson_order(aligned));
  return f / (f - 1.0);
}

ErrorEstimatePlan plan_error_estimate(const SixDof& sys, const RunOptions& opt) {
  const Vehicle& v = sys.vehicle();
  ErrorEstimatePlan p;
  p.check = opt;
  switch (opt.integrator) {
    case IntegratorKind::Cvode:
    case IntegratorKind::Erk: {
      // Either adaptive integrator: the same one rerun at tighter tolerances.
      const bool erk = opt.integrator == IntegratorKind::Erk;
      const double rtol = erk ? opt.erk.rtol : opt.cvode.rtol, atol = erk ? opt.erk.atol : opt.cvode.atol;
      if (!(rtol > kMinCheckRtol))
        throw InputError("--error-estimate", fmt::format("needs rtol > {:g} (the check run is 100x tighter)", kMinCheckRtol));
      const double f = std::min(kCheckRtolFactor, rtol / kMinCheckRtol);
      (erk ? p.check.erk.rtol : p.check.cvode.rtol) = rtol / f;
      (erk ? p.check.erk.atol : p.check.cvode.atol) = atol / f;
      auto& groups = erk ? p.check.erk.atol_groups : p.check.cvode.atol_groups;
      if (groups) groups = groups->scaled(1.0 / f);  // every group tightened alike
      p.factor = 1.0;
      p.method = erk ? "erk_tolerance_over_100" : "cvode_tolerance_over_100";
      p.description = fmt::format("{} rerun at rtol {:g}, atol {:g}{}", erk ? "ERK" : "CVODE", rtol / f, atol / f,
                                  f < kCheckRtolFactor ? fmt::format(" (only {:g}x tighter)", f) : "");
      break;
    }
    case IntegratorKind::Rk4: {
      const double dtb = opt.rk4.dt_burn > 0.0 ? opt.rk4.dt_burn : v.sim.dt_burn_s;
      const double dtc = opt.rk4.dt_coast > 0.0 ? opt.rk4.dt_coast : v.sim.dt_coast_s;
      p.check.rk4.dt_burn = dtb / 2;
      p.check.rk4.dt_coast = dtc / 2;
      p.factor = richardson_factor(opt.rk4.align);
      p.method = "richardson_half_step";
      p.description = fmt::format("Richardson, rk4 rerun at dt_burn {:g} s, dt_coast {:g} s, factor {:.4g} (order {:g})",
                                  dtb / 2, dtc / 2, p.factor, richardson_order(opt.rk4.align));
      // Straddled jumps make the error J·h·c(θ) with θ, the jump's place in its step, different at
      // dt and dt/2: the difference of the two runs then says little (validation/convergence.md:
      // on crv7_bats 10 of 56 such estimates were below half the true error).
      if (!opt.rk4.align)
        p.description += "; UNRELIABLE without step alignment: steps straddle discontinuities";
      break;
    }
    case IntegratorKind::Legacy:
      throw InputError("--error-estimate", "not available for the legacy integrator (use cvode, erk or rk4)");
  }
  return p;
}

std::vector<EstimatedQuantity> estimate_summary_errors(const FlightSummary& a, const FlightSummary& b, double factor) {
  std::vector<EstimatedQuantity> out;
  for (const auto& q : top_quantities()) {
    const auto va = q.get(a), vb = q.get(b);
    if (!va || !vb) continue;
    out.push_back({q.key, std::nullopt, q.label, q.unit, *va, *vb, estimate(*va, *vb, factor)});
  }
  for (std::size_t i = 0; i < std::min(a.stages.size(), b.stages.size()); ++i)
    for (const auto& q : stage_quantities()) {
      const auto &va = a.stages[i].*q.member, &vb = b.stages[i].*q.member;
      if (!va || !vb) continue;
      out.push_back({q.key, i, a.stages[i].name + " " + q.label, q.unit, *va, *vb, estimate(*va, *vb, factor)});
    }
  return out;
}

ErrorEstimateReport estimate_run_errors(const SixDof& sys, const RunOptions& opt, const FlightResult& primary) {
  ErrorEstimateReport rep;
  rep.plan = plan_error_estimate(sys, opt);
  if (primary.summary.failed()) {
    rep.note = "the run itself failed; no error estimate";
    return rep;
  }
  const FlightResult chk = simulate(sys, rep.plan.check);
  rep.check_status = chk.summary.status;
  rep.check_stats = chk.integration.stats;
  if (chk.summary.status != primary.summary.status) {
    rep.note = fmt::format("the check run ended with status {} ({}), the run with {}: no error estimate",
                           chk.summary.status, chk.summary.message, primary.summary.status);
    return rep;
  }
  rep.available = true;
  rep.quantities = estimate_summary_errors(primary.summary, chk.summary, rep.plan.factor);
  return rep;
}

void apply_error_estimates(nlohmann::json& j, const ErrorEstimateReport& rep) {
  using nlohmann::json;
  const RunOptions& c = rep.plan.check;
  json settings = {{"integrator", integrator_name(c.integrator)}};
  if (c.integrator == IntegratorKind::Cvode) {
    settings["rtol"] = c.cvode.rtol;
    settings["atol"] = c.cvode.atol;
  } else if (c.integrator == IntegratorKind::Erk) {
    settings["rtol"] = c.erk.rtol;
    settings["atol"] = c.erk.atol;
    settings["table"] = c.erk.table;
  } else {
    settings["dt_burn_s"] = c.rk4.dt_burn;
    settings["dt_coast_s"] = c.rk4.dt_coast;
    settings["align_to_discontinuities"] = c.rk4.align;
  }
  const SolverStats& st = rep.check_stats;
  j["error_estimate"] = {
      {"available", rep.available},
      {"method", rep.plan.method},
      {"description", rep.plan.description},
      {"factor", rep.plan.factor},
      {"formula", "error_estimate = max(factor * |value - value_check|, 4 * eps * |value|)"},
      {"scope", "integration error only (not the model's); estimates: the estimated error of every summary "
                "quantity K at the same key path as K (stages by index), in K's unit; the values themselves stay "
                "where they are, unchanged"},
      {"check_settings", settings},
      {"check_status", rep.check_status},
      {"check_solver_statistics", {{"steps", st.steps}, {"rhs_evals", st.rhs_evals}, {"wall_time_s", st.wall_time_s}}},
      {"note", rep.note}};
  if (!rep.available) return;
  // The summary keeps its shape (scripts read the same keys with or without --error-estimate);
  // the estimates mirror it: error_estimate.estimates.K, error_estimate.estimates.stages[i].K.
  json est = json::object();
  const std::size_t n_stages = j.contains("stages") ? j["stages"].size() : 0;
  if (n_stages > 0) {
    est["stages"] = json::array();
    for (std::size_t i = 0; i < n_stages; ++i) est["stages"].push_back({{"name", j["stages"][i].value("name", "")}});
  }
  for (const auto& q : rep.quantities) {
    if (q.stage) {
      if (*q.stage >= n_stages) continue;
      est["stages"][*q.stage][q.key] = q.error_estimate;
    } else {
      est[q.key] = q.error_estimate;
    }
  }
  j["error_estimate"]["estimates"] = est;
}

std::string error_estimate_text(const ErrorEstimateReport& rep) {
  if (!rep.available) return fmt::format("  error estimate: {}\n", rep.note);
  std::string t = fmt::format("  estimated integration errors ({}):\n", rep.plan.description);
  for (const auto& q : rep.quantities) {
    const double e = q.error_estimate;
    // Enough decimals to show the digit the estimate reaches; at least 4, at most 12.
    int dec = 4;
    if (e > 0.0 && std::isfinite(e)) dec = std::clamp(1 - static_cast<int>(std::floor(std::log10(e))), 4, 12);
    const std::string unit = q.unit.empty() ? std::string() : " " + q.unit;
    t += fmt::format("    {:<32} {:.{}f}{} ± {:.0e}{}\n", q.label, q.value, dec, unit, e, unit);
  }
  return t;
}

}  // namespace balsim
