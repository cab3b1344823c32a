// balsim — stats.json and the printed summary (see include/balsim/studies/report.hpp).
#include "balsim/studies/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace balsim::studies {

namespace {

using nlohmann::json;

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

/// Outcome columns whose statistics are reported, with their samples.csv names.
const std::vector<std::string>& reported() {
  static const std::vector<std::string> c = {"impact_x [m]",  "impact_y [m]",      "downrange [m]",
                                             "crossrange [m]", "ground_range [m]", "azimuth [deg]",
                                             "apogee [m]",    "flight_time [s]",   "impact_speed [m/s]",
                                             "max_mach [-]",  "max_qbar [Pa]"};
  return c;
}

json summary_json(const Summary1D& s) {
  json j = {{"n", s.n}, {"mean", s.mean}, {"mean_ci", {opt(s.mean_lo), opt(s.mean_hi)}}, {"sd", s.sd},
            {"min", s.min}, {"max", s.max}};
  json ps = json::array();
  for (const auto& p : s.percentiles)
    ps.push_back({{"percent", 100.0 * p.p}, {"value", p.value}, {"ci", {opt(p.lo), opt(p.hi)}}});
  j["percentiles"] = ps;
  return j;
}

}  // namespace

const std::vector<double>& report_percentiles() {
  static const std::vector<double> p = {0.01, 0.05, 0.5, 0.95, 0.99, 0.99865};
  return p;
}

const std::vector<double>& report_probabilities() {
  static const std::vector<double> p = {0.5, 0.9, 0.99, 0.9973};
  return p;
}

json outcome_json(const Outcome& o) {
  json j = {{"status", o.status},
            {"impact_x_m", o.impact_x_m},
            {"impact_y_m", o.impact_y_m},
            {"downrange_m", o.downrange_m},
            {"crossrange_m", o.crossrange_m},
            {"ground_range_m", o.ground_range_m},
            {"azimuth_deg", o.azimuth_deg},
            {"apogee_m", o.apogee_m},
            {"flight_time_s", o.flight_time_s},
            {"max_mach", o.max_mach},
            {"max_qbar_pa", o.max_qbar_pa}};
  if (!o.reason.empty()) j["reason"] = o.reason;
  return j;
}

json study_stats(const SampleTable& t, const Study& s, const Outcome& nominal, double conf) {
  json j;
  j["samples"] = t.values.size();
  j["seed"] = s.seed;
  j["confidence"] = conf;
  if (!s.formulation_note.empty()) j["formulation_note"] = s.formulation_note;
  j["nominal"] = outcome_json(nominal);

  // Which samples are which (report.hpp, "Populations").
  std::vector<std::size_t> fail_cols;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string& n = t.columns[c];
    if (n.size() > 12 && (n.ends_with(".no_ignition") || n.ends_with(".burn_fraction"))) fail_cols.push_back(c);
  }
  std::vector<std::size_t> ok, perf;
  std::map<std::string, long> not_ok;
  json not_ok_list = json::array();
  for (std::size_t i = 0; i < t.values.size(); ++i) {
    if (t.status[i] != "ok") {
      ++not_ok[t.status[i]];
      if (not_ok_list.size() < 20) not_ok_list.push_back({{"sample", t.values[i][0]}, {"status", t.status[i]},
                                                          {"reason", t.reason[i]}});
      continue;
    }
    ok.push_back(i);
    bool failure = false;
    for (std::size_t c : fail_cols) {
      const bool burn = t.columns[c].ends_with(".burn_fraction");
      failure = failure || (burn ? t.values[i][c] != 1.0 : t.values[i][c] != 0.0);
    }
    if (!failure) perf.push_back(i);
  }
  j["counts"] = {{"ok", ok.size()},
                 {"performance", perf.size()},
                 {"with_failure_mode", ok.size() - perf.size()},
                 {"excluded", t.values.size() - ok.size()},
                 {"excluded_by_status", not_ok}};
  j["excluded_samples"] = not_ok_list;

  const auto col = [&](const std::vector<std::size_t>& rows, const std::string& name) {
    const std::size_t c = t.column(name);
    std::vector<double> v;
    for (std::size_t i : rows) v.push_back(t.values[i][c]);
    return v;
  };
  json outs;
  for (const auto& name : reported()) outs[name] = summary_json(summarize(col(perf, name), report_percentiles(), conf));
  j["outcomes"] = outs;

  if (perf.size() >= 3) {
    try {
      const Impact2D im = impact_stats(col(perf, "impact_x [m]"), col(perf, "impact_y [m]"), report_probabilities(), conf);
      json e = json::array();
      for (const auto& el : im.ellipses)
        e.push_back({{"probability", el.probability}, {"k", el.k}, {"semi_major_m", el.semi_major_m},
                     {"semi_minor_m", el.semi_minor_m}, {"angle_deg", el.angle_deg}, {"inside", el.inside},
                     {"inside_ci", {el.inside_lo, el.inside_hi}}});
      j["impact"] = {{"frame", "F_I ground plane: x downrange of the launcher's x axis, y to its right [m]"},
                     {"mean_m", {im.mean_x, im.mean_y}},
                     {"covariance_m2", {{im.cxx, im.cxy}, {im.cxy, im.cyy}}},
                     {"ellipses", e},
                     {"cep_m", im.cep_m},
                     {"cep_ci_m", {opt(im.cep_lo), opt(im.cep_hi)}},
                     {"cep_about", "the mean point of impact"}};
    } catch (const std::invalid_argument& ex) {
      j["impact"] = {{"error", ex.what()}};
    }
  }
  // Wilks: a distribution-free 99.73 % / 90 % upper bound on ground range.
  json w;
  for (const auto& [label, rows] : {std::pair{"all_ok", &ok}, std::pair{"performance", &perf}}) {
    std::vector<double> gr = col(*rows, "ground_range [m]");
    std::sort(gr.begin(), gr.end());
    const auto k = gr.empty() ? std::nullopt : wilks_rank(static_cast<long>(gr.size()), 0.9973, 0.90);
    if (k) w[label] = {{"bound_m", gr[static_cast<std::size_t>(*k - 1)]}, {"rank", *k}, {"n", gr.size()}};
    else w[label] = {{"bound_m", nullptr}, {"n", gr.size()}, {"note", "too few samples: at least 852 are needed"}};
  }
  j["wilks_ground_range_99.73_90"] = w;

  // Variance shares: regression of the impact coordinates and apogee on the drawn parameters.
  std::vector<std::string> pnames;
  std::vector<std::vector<double>> X;
  const std::size_t first = t.column("status") + 1, last = t.column("impact_x [m]");
  for (std::size_t c = first; c < last; ++c) {
    pnames.push_back(t.columns[c]);
    std::vector<double> v;
    for (std::size_t i : perf) v.push_back(t.values[i][c]);
    X.push_back(std::move(v));
  }
  json shares;
  for (const char* name : {"downrange [m]", "crossrange [m]", "apogee [m]"}) {
    const Regression r = variance_shares(X, pnames, col(perf, name));
    json list = json::array();
    for (const auto& sh : r.shares) list.push_back({{"parameter", sh.name}, {"share", sh.share}, {"coefficient", sh.coefficient}});
    shares[name] = {{"r2", r.r2}, {"shares", list}};
  }
  j["variance_shares"] = shares;
  return j;
}

json montecarlo_stats(const std::string& samples_csv, const Study& s, double confidence, const json& settings) {
  const FlightEngine engine(s.run, s.nominal.launch.psi0_rad);
  const Outcome nominal = engine.fly(s.nominal);
  json stats = study_stats(parse_samples(samples_csv), s, nominal, confidence);
  // No thread or rank count: the files do not depend on them.
  stats["settings"] = settings;
  return stats;
}

std::string stats_text(const json& st) {
  std::string s;
  const auto& c = st["counts"];
  s += fmt::format("{} samples (seed {}): {} reached the ground ({} without, {} with a failure mode), {} excluded\n",
                   st["samples"].get<long>(), st["seed"].get<std::uint64_t>(), c["ok"].get<long>(),
                   c["performance"].get<long>(), c["with_failure_mode"].get<long>(), c["excluded"].get<long>());
  for (const auto& [k, v] : c["excluded_by_status"].items()) s += fmt::format("  excluded, {}: {}\n", k, v.get<long>());
  if (st.contains("formulation_note")) s += "note: " + st["formulation_note"].get<std::string>() + "\n";
  s += fmt::format("{:<20} {:>12} {:>10} {:>12} {:>12} {:>12} {:>12}\n", "outcome (performance)", "mean", "sd",
                   "p1", "p50", "p99", "p99.865");
  for (const auto& [name, o] : st["outcomes"].items()) {
    if (o["n"].get<long>() == 0) continue;
    const auto& p = o["percentiles"];
    s += fmt::format("{:<20} {:>12.6g} {:>10.4g} {:>12.6g} {:>12.6g} {:>12.6g} {:>12.6g}\n", name,
                     o["mean"].get<double>(), o["sd"].get<double>(), p[0]["value"].get<double>(),
                     p[2]["value"].get<double>(), p[4]["value"].get<double>(), p[5]["value"].get<double>());
  }
  if (st.contains("impact") && st["impact"].contains("ellipses")) {
    const auto& im = st["impact"];
    s += fmt::format("mean impact ({:.2f}, {:.2f}) m; CEP {:.2f} m about it\n", im["mean_m"][0].get<double>(),
                     im["mean_m"][1].get<double>(), im["cep_m"].get<double>());
    for (const auto& e : im["ellipses"])
      s += fmt::format("  {:6.2f} % ellipse (k = {:.4f}): {:9.2f} x {:8.2f} m at {:6.1f} deg; inside {:.4f} [{:.4f}, {:.4f}]\n",
                       100 * e["probability"].get<double>(), e["k"].get<double>(), e["semi_major_m"].get<double>(),
                       e["semi_minor_m"].get<double>(), e["angle_deg"].get<double>(), e["inside"].get<double>(),
                       e["inside_ci"][0].get<double>(), e["inside_ci"][1].get<double>());
  }
  for (const auto& [k, w] : st["wilks_ground_range_99.73_90"].items())
    s += w["bound_m"].is_null() ? fmt::format("Wilks 99.73 %/90 % ground range ({}): n = {} is too few (852 needed)\n",
                                              k, w["n"].get<long>())
                                : fmt::format("Wilks 99.73 %/90 % ground range ({}): {:.2f} m (rank {} of {})\n", k,
                                              w["bound_m"].get<double>(), w["rank"].get<long>(), w["n"].get<long>());
  for (const auto& [name, r] : st["variance_shares"].items()) {
    s += fmt::format("variance of {} (R^2 = {:.3f}):", name, r["r2"].get<double>());
    int k = 0;
    for (const auto& sh : r["shares"]) {
      if (k++ == 4) break;
      s += fmt::format(" {} {:.1f} %;", sh["parameter"].get<std::string>(), 100 * sh["share"].get<double>());
    }
    s += "\n";
  }
  return s;
}

}  // namespace balsim::studies
