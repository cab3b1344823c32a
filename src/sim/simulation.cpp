// balsim — one flight: simulate() on a SixDof with any integrator, its events, rows and summary
// (include/balsim/sim/simulation.hpp; the Problem is built in src/sim/flight_problem.cpp, the
// trajectory columns in src/sim/trajectory_columns.cpp).
#include "balsim/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <cmath>
#include <functional>
#include <optional>
#include <string_view>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/integrators/integrator.hpp"
#include "balsim/integrators/recycler.hpp"
#include "balsim/integrators/session.hpp"
#include "balsim/legacy/legacy_loop.hpp"
#include "balsim/sim/run_budget.hpp"
#include "balsim/sim/sanity.hpp"
#include "flight_problem.hpp"

namespace balsim {

using sim_detail::build_problem;
using sim_detail::ProblemStore;

namespace {
double speed(const FlightPoint& fp) { return fp.v_I.norm(); }

const char* atmosphere_name(const Vehicle& v) {
  return v.atmosphere.model == AtmosphereModel::US1976 ? "US1976" : "Legacy1962";
}

}  // namespace

const char* integrator_name(IntegratorKind k) { return integrator_info(k).name; }


RunBudget effective_budget(const RunOptions& opt) {
  if (opt.integrator == IntegratorKind::Legacy) return {};
  RunBudget b = opt.budget;
  if (b.max_steps == 0 && integrator_info(opt.integrator).adaptive) b.max_steps = kDefaultStepBudget;
  return b;
}

struct FlightWorkspace::Impl {
  Problem problem;
  ProblemStore store;
  IntegratorSettings settings;
  std::vector<double> row, last_y;
  Recycler<EventRecord> events;
  Recycler<StageSummary> stages;
};

FlightWorkspace::FlightWorkspace() : impl_(std::make_unique<Impl>()) {}
FlightWorkspace::~FlightWorkspace() = default;
FlightWorkspace::FlightWorkspace(FlightWorkspace&&) noexcept = default;
FlightWorkspace& FlightWorkspace::operator=(FlightWorkspace&&) noexcept = default;

namespace {

/// `res` as a default FlightResult, its storage kept (strings, the stage and event lists).
void clear_result(FlightResult& res, FlightWorkspace::Impl& w) {
  res.rows.clear();
  res.row_event.clear();
  res.row_state.clear();
  res.row_mode.clear();
  w.events.recycle(res.events);
  if (w.store.keep) w.events.top_up(res.events, kPreparedEvents, [](EventRecord& e) { e.name.reserve(kEventNameRoom); });
  FlightSummary& sum = res.summary;
  std::string status = std::move(sum.status), message = std::move(sum.message);
  std::vector<StageSummary> stages = std::move(sum.stages);
  w.stages.recycle(stages);
  sum = FlightSummary{};
  sum.status = std::move(status);
  sum.status.clear();
  sum.message = std::move(message);
  sum.message.clear();
  sum.stages = std::move(stages);
  res.y_final.clear();
}

/// simulate() on a workspace: the one flight path (simulate() runs it on a fresh one).
void fly(const SixDof& sys, const RunOptions& opt, IntegratorSession* session, FlightWorkspace::Impl& w,
         FlightResult& res) {
  const Vehicle& v = sys.vehicle();
  clear_result(res, w);
  res.warnings = sys.propulsion().warnings();
  // Kink events serve error-controlled steps only (KinkSettings).
  Problem& p = w.problem;
  build_problem(sys, opt.sample_dt, integrator_info(opt.integrator).adaptive ? opt.kinks : KinkSettings{}, p, w.store);
  p.budget = effective_budget(opt);
  // Without rows the samples are dropped unread: no grid, so the driver does not evaluate the
  // dense output for them (≈ 11 % of an ERK dispersion flight). Steps never depend on samples;
  // the legacy loop takes its output interval from p.sample_dt.
  if (!opt.record_rows && opt.integrator != IntegratorKind::Legacy) p.sample_dt = 0.0;

  auto& sum = res.summary;
  std::vector<double>& row = w.row;
  double max_alt = -1e300, max_alt_t = 0.0;
  std::vector<double>& last_y = w.last_y;
  last_y.clear();
  double last_t = 0.0;
  int last_mode = 0;
  // The end of the flight: the Final record, or after a failure the last good state.
  const auto fill_final = [&](const FlightPoint& fp, double t) {
    sum.final_mass_kg = fp.mass.mass_kg;
    sum.flight_time_s = t;
    sum.range_m = fp.r_I.x() - v.launch.x0_m;
    sum.cross_range_m = fp.r_I.y() - v.launch.y0_m;
    sum.impact_speed_mps = speed(fp);
    if (!sys.earth().flat()) {
      const GeodesicLine g = sys.earth().geodesic_from_site(fp.earth.latitude_rad, fp.earth.longitude_rad);
      sum.geodetic = FlightSummary::Geodetic{fp.earth.latitude_rad, fp.earth.longitude_rad, fp.altitude_m,
                                             g.distance_m, g.azimuth_rad};
    }
  };
  const auto record = [&](const Record& r) {
    last_y.assign(r.y.begin(), r.y.end());
    last_t = r.t;
    last_mode = r.mode;
    if (!opt.record_rows && r.kind == RecordKind::Sample) return;
    FlightPoint fp;
    Branch b;  // rows show the value at t itself (right limit at a discontinuity)
    b.mode = r.mode;
    if (r.held != nullptr) sys.evaluate(r.t, r.y, b, fp, {}, *r.held);  // the legacy block's terms
    else sys.evaluate(r.t, r.y, b, fp);
    if (opt.record_rows) {
      trajectory_row(fp, v, row);
      res.rows.push_back(row);
      res.row_state.emplace_back(r.y.begin(), r.y.end());
      res.row_mode.push_back(r.mode);
      res.row_event.push_back(r.kind == RecordKind::Event && r.event_name ? *r.event_name
                            : r.kind == RecordKind::Initial                ? "start"
                            : r.kind == RecordKind::Final                  ? "end"
                                                                           : "");
    }
    if (fp.aero.mach > sum.max_mach) { sum.max_mach = fp.aero.mach; sum.max_mach_time_s = r.t; }
    if (fp.aero.qbar > sum.max_qbar_pa) { sum.max_qbar_pa = fp.aero.qbar; sum.max_qbar_time_s = r.t; }
    if (fp.altitude_m > max_alt) { max_alt = fp.altitude_m; max_alt_t = r.t; }
    if (r.kind == RecordKind::Event && r.event_name) {
      const std::string& name = *r.event_name;
      EventRecord& e = w.events.next(res.events);
      e.name = name;
      e.t_s = r.t;
      e.altitude_m = fp.altitude_m;
      e.speed_mps = speed(fp);
      e.mach = fp.aero.mach;
      if (name == "apogee" && (!sum.apogee_from_event || fp.altitude_m > sum.apogee_m)) {
        sum.apogee_from_event = true;
        sum.apogee_m = fp.altitude_m;
        sum.apogee_time_s = r.t;
      } else if (name == "rail_exit" && !sum.rail_exit_time_s) {
        sum.rail_exit_time_s = r.t;
        sum.rail_exit_speed_mps = speed(fp);
      } else if (name == "liftoff" && !sum.liftoff_time_s) {
        sum.liftoff_time_s = r.t;
      } else if (name.rfind("burnout:", 0) == 0) {
        for (auto& st : sum.stages)
          if (std::string_view(name).substr(8) == st.name) {  // "burnout:" + the stage's name
            st.burnout_time_s = r.t;
            st.burnout_speed_mps = speed(fp);
            st.burnout_altitude_m = fp.altitude_m;
            st.burnout_mach = fp.aero.mach;
            st.burnout_static_margin_cal = static_margin_calibres(fp.aero.xcp_m, fp.mass.cg_R.x(), v.aero.ref_diameter_m);
          }
      }
    }
    if (r.kind == RecordKind::Initial) {
      sum.initial_mass_kg = fp.mass.mass_kg;
      sum.launch_static_margin_cal = static_margin_calibres(fp.aero.xcp_m, fp.mass.cg_R.x(), v.aero.ref_diameter_m);
    }
    if (r.kind == RecordKind::Final) fill_final(fp, r.t);
  };
  // A reference to the lambda: std::function holds it without allocating.
  const Recorder rec = std::ref(record);
  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    StageSummary& st = w.stages.next(sum.stages);
    std::string name = std::move(st.name);  // every member reset; the name keeps its storage
    st = StageSummary{};
    st.name = std::move(name);
    st.name = v.stages[i].name;
    st.failed = v.stages[i].failed;
    st.ignition_time_s = v.stages[i].ignition_time_s;
    sum.propellant_loaded_kg += v.motor_types[v.stages[i].motor_type].propellant_mass_kg * v.stages[i].motor_count;
  }

  // The integrators end a run whose step leaves a model's range themselves; this catches what
  // escapes them (the first step of the legacy loop, a recorder call): the run ends on the last
  // recorded state.
  const auto step_failed = [&](const char* method, const OutOfModelRange& e) {
    res.integration.status = Status::SolverFailure;
    res.integration.message = step_left_model_range(method, last_t, e.what());
    res.integration.t_final = last_t;
    res.integration.y_final = last_y;
    res.integration.mode_final = last_mode;
  };
  switch (opt.integrator) {
    case IntegratorKind::Cvode:
    case IntegratorKind::Erk:
    case IntegratorKind::Rk4: {
      IntegratorSettings& is = w.settings;  // assigned member by member: the ERK table name keeps its storage
      is.kind = opt.integrator;
      is.cvode = opt.cvode;
      is.erk = opt.erk;
      is.rk4 = opt.rk4;
      if (is.rk4.dt_burn <= 0.0) is.rk4.dt_burn = v.sim.dt_burn_s;
      if (is.rk4.dt_coast <= 0.0) is.rk4.dt_coast = v.sim.dt_coast_s;
      try {
        if (session) session->integrate(p, is, rec, res.integration);
        else res.integration = integrate(p, is, rec);
      } catch (const OutOfModelRange& e) {
        if (integrator_info(opt.integrator).adaptive) throw;
        step_failed(integrator_name(opt.integrator), e);
      }
      break;
    }
    case IntegratorKind::Legacy: {
      LegacySettings ls = opt.legacy;
      if (ls.output_dt <= 0.0) ls.output_dt = p.sample_dt;
      LegacyTotals tot;
      try {
        res.integration = integrate_legacy(sys, ls, rec, &tot);
        if (res.integration.status == Status::SolverFailure) break;  // the last good state, below
        // The summary holds what OUTAB prints (docs/legacy.md), not balsim's located values.
        sum.listing_values = true;
        sum.range_m = tot.range_x_m;
        sum.apogee_m = tot.apogee_m;
        sum.apogee_time_s = tot.apogee_time_s;
        sum.apogee_from_event = true;
        sum.max_mach = tot.max_mach;
        sum.max_mach_time_s = tot.max_mach_time_s;
        sum.max_qbar_pa = tot.max_qbar_pa;
        sum.max_qbar_time_s = tot.max_qbar_time_s;
        if (tot.rows > 200)  // MAIN 251: IF(IOUT−199) 252,290,290 — the D(60,200) array
          res.warnings.push_back("legacy: " + std::to_string(tot.rows) + " output rows; the 1983 program ends "
                                 "the shot at row 200 (A1.2 item 8: t_max/DELPT + 1 <= 200)");
      } catch (const OutOfModelRange& e) {
        step_failed("legacy", e);
      }
      break;
    }
  }
  res.y_final.assign(res.integration.y_final.begin(), res.integration.y_final.end());
  if (res.integration.status == Status::SolverFailure && !res.y_final.empty()) {
    // No Final record after a failure: the summary describes the last good state.
    FlightPoint fp;
    Branch b;
    b.mode = res.integration.mode_final;
    sys.evaluate(res.integration.t_final, res.y_final, b, fp);
    fill_final(fp, res.integration.t_final);
  }
  if (!sum.apogee_from_event) { sum.apogee_m = max_alt; sum.apogee_time_s = max_alt_t; }
  sum.apogee_above_launch_m = sum.apogee_m - v.launch.altitude_m;
  sum.message = res.integration.message;
  switch (res.integration.status) {
    case Status::TerminalEvent: sum.status = "ok"; break;
    case Status::Ok: sum.status = "time_limit"; break;
    case Status::SolverFailure: sum.status = "solver_failure"; break;
  }
  const std::string& why = res.integration.message;
  const bool ceiling = why == kModelCeilingEvent, floor = why == kModelFloorEvent;
  if (res.integration.status == Status::TerminalEvent && (ceiling || floor)) {
    // The flight reached the end of the atmosphere's range: a distinct status (exit 3).
    sum.status = "model_range";
    sum.message = std::string("the flight left the ") + atmosphere_name(v) + " atmosphere's range at its " +
                  (ceiling ? "ceiling, " : "floor, ") +
                  message_number(ceiling ? sys.atmosphere().flight_ceiling_m() : sys.atmosphere().min_altitude_m()) +
                  " m above sea level, at t = " + message_number(res.integration.t_final, 17) +
                  " s; the trajectory up to there is kept (docs/models/flight-limits.md)";
  } else if (res.integration.status == Status::SolverFailure && is_left_model_range(why)) {
    sum.status = "model_range";  // a fixed step (rk4, the 1983 loop) left a model's range
  } else if (res.integration.status == Status::SolverFailure && why.rfind(kRunLimitMessage, 0) == 0) {
    sum.status = "run_limit";
    sum.message = why + "; the flight is probably diverging (a damping coefficient clp, cmq or cnr of the wrong "
                        "sign?); the trajectory up to there is kept (--step-budget, --event-rows raise the limits)";
  }
}

}  // namespace

FlightResult simulate(const SixDof& sys, const RunOptions& opt, IntegratorSession* session) {
  FlightWorkspace::Impl w;
  w.store.keep = false;  // one flight: no room made for others
  FlightResult res;
  fly(sys, opt, session, w, res);
  return res;
}

void simulate(const SixDof& sys, const RunOptions& opt, IntegratorSession& session, FlightWorkspace& ws,
              FlightResult& out) {
  fly(sys, opt, &session, *ws.impl_, out);
}

}  // namespace balsim
