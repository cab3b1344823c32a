// balsim — the linearised dispersion study (see include/balsim/studies/linear.hpp).
#include "balsim/studies/linear.hpp"

#include <fmt/format.h>

#include <cmath>

#include "balsim/error.hpp"
#include "balsim/studies/report.hpp"
#include "balsim/studies/stats.hpp"

namespace balsim::studies {

namespace {

using nlohmann::json;

/// Mean and σ of every drawn column (failure columns: σ = 0, at "no failure").
void moments(const Study& s, std::vector<double>& mean, std::vector<double>& sigma) {
  const Draw nom = nominal_draw(s.spec, s.nominal);
  mean = nom.values;
  sigma.assign(mean.size(), 0.0);
  std::size_t c = 0;
  for (const auto& p : s.spec.parameters) {
    const double e = p.dist.expectation(), sd = p.dist.stddev();
    switch (p.apply) {
      case Apply::Offset: mean[c] = p.nominal + e; sigma[c] = sd; break;
      case Apply::Relative: mean[c] = p.nominal * (1.0 + e); sigma[c] = sd * std::fabs(p.nominal); break;
      case Apply::Absolute: mean[c] = e; sigma[c] = sd; break;
    }
    ++c;
  }
  const auto plain = [&](const std::optional<Distribution>& d, double base) {
    if (!d) return;
    mean[c] = base + d->expectation();
    sigma[c] = d->stddev();
    ++c;
  };
  plain(s.spec.wind.scale, 0.0);
  plain(s.spec.wind.rotation_deg, 0.0);
  if (s.spec.wind.level_sigma_mps > 0.0)
    for (std::size_t k = 0; k < 2 * s.nominal.wind.alt_m.size(); ++k) sigma[c++] = s.spec.wind.level_sigma_mps;
  plain(s.spec.atmosphere.temperature_pct, 0.0);
  plain(s.spec.atmosphere.pressure_pct, 0.0);
}

/// Input covariance between drawn columns a, b (the wind levels' Gauss–Markov correlation).
double input_cov(const std::vector<std::string>& names, const std::vector<double>& sigma, double rho, std::size_t a,
                 std::size_t b) {
  if (a == b) return sigma[a] * sigma[a];
  const auto level = [&](const std::string& n, std::size_t& k, char& comp) {
    if (n.rfind("wind.level[", 0) != 0) return false;
    k = std::stoul(n.substr(11));
    comp = n[n.size() - 5];  // "...dw1_mps" → '1'
    return true;
  };
  std::size_t ka = 0, kb = 0;
  char ca = 0, cb = 0;
  if (!level(names[a], ka, ca) || !level(names[b], kb, cb) || ca != cb) return 0.0;
  const double lag = static_cast<double>(ka > kb ? ka - kb : kb - ka);
  return std::pow(rho, lag) * sigma[a] * sigma[b];
}

}  // namespace

LinearStudy linear_study(const Study& s, const FlightEngine& engine) {
  LinearStudy l;
  std::vector<double> mean, sigma;
  moments(s, mean, sigma);
  const std::vector<std::string> names = draw_columns(s.spec, s.nominal);
  SampleWorkspace ws(s.nominal);
  const auto fly = [&](const std::vector<double>& q) {
    ws.draw.values = q;  // copy-assignment: the draw's storage is reused
    try {
      return engine.fly(ws.apply(s.spec, s.nominal));
    } catch (const InputError& e) {
      Outcome o;
      o.status = "invalid";
      o.reason = e.what();
      return o;
    }
  };
  l.center = fly(mean);
  std::vector<std::size_t> used;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (!(sigma[j] > 0.0)) continue;
    std::vector<double> up = mean, dn = mean;
    up[j] += sigma[j];
    dn[j] -= sigma[j];
    const Outcome a = fly(up), b = fly(dn);
    if (!a.ok() || !b.ok()) {
      l.failures.push_back(names[j] + ": " + (a.ok() ? b.reason : a.reason));
      continue;
    }
    const double h2 = 2.0 * sigma[j];
    l.terms.push_back({names[j], mean[j], sigma[j], (a.impact_x_m - b.impact_x_m) / h2,
                       (a.impact_y_m - b.impact_y_m) / h2, (a.downrange_m - b.downrange_m) / h2,
                       (a.crossrange_m - b.crossrange_m) / h2, (a.apogee_m - b.apogee_m) / h2});
    used.push_back(j);
  }
  const double rho = s.spec.wind.level_correlation;
  for (std::size_t a = 0; a < l.terms.size(); ++a)
    for (std::size_t b = 0; b < l.terms.size(); ++b) {
      const double c = input_cov(names, sigma, rho, used[a], used[b]);
      if (c == 0.0) continue;
      const LinearTerm &ta = l.terms[a], &tb = l.terms[b];
      l.cxx += ta.d_x * c * tb.d_x;
      l.cxy += ta.d_x * c * tb.d_y;
      l.cyy += ta.d_y * c * tb.d_y;
      l.var_down += ta.d_down * c * tb.d_down;
      l.var_cross += ta.d_cross * c * tb.d_cross;
      l.var_apogee += ta.d_apogee * c * tb.d_apogee;
    }
  return l;
}

json linear_json(const LinearStudy& l, const json& mc) {
  json j;
  j["method"] = "central differences, step = one standard deviation of each input; C = J Sigma J^T";
  j["center"] = outcome_json(l.center);
  j["covariance_m2"] = {{l.cxx, l.cxy}, {l.cxy, l.cyy}};
  json el = json::array();
  for (double P : report_probabilities()) {
    const Ellipse e = ellipse_of(l.cxx, l.cxy, l.cyy, P);
    el.push_back({{"probability", P}, {"k", e.k}, {"semi_major_m", e.semi_major_m}, {"semi_minor_m", e.semi_minor_m},
                  {"angle_deg", e.angle_deg}});
  }
  j["ellipses"] = el;
  j["sd_m"] = {{"downrange", std::sqrt(l.var_down)}, {"crossrange", std::sqrt(l.var_cross)},
               {"apogee", std::sqrt(l.var_apogee)}};
  json terms = json::array();
  for (const auto& t : l.terms) {
    const auto share = [](double d, double sd, double var) { return var > 0 ? d * d * sd * sd / var : 0.0; };
    terms.push_back({{"parameter", t.name}, {"center", t.center}, {"sigma", t.sigma},
                     {"d_impact_x", t.d_x}, {"d_impact_y", t.d_y}, {"d_downrange", t.d_down},
                     {"d_crossrange", t.d_cross}, {"d_apogee", t.d_apogee},
                     {"share_downrange", share(t.d_down, t.sigma, l.var_down)},
                     {"share_crossrange", share(t.d_cross, t.sigma, l.var_cross)},
                     {"share_apogee", share(t.d_apogee, t.sigma, l.var_apogee)}});
  }
  j["terms"] = terms;
  j["not_linearised"] = l.failures;
  // Comparison with the Monte Carlo run (performance samples).
  json cmp;
  if (mc.contains("impact") && mc["impact"].contains("ellipses")) {
    const auto& im = mc["impact"];
    cmp["mean_offset_m"] = {l.center.impact_x_m - im["mean_m"][0].get<double>(),
                            l.center.impact_y_m - im["mean_m"][1].get<double>()};
    json ratios = json::array();
    for (std::size_t k = 0; k < el.size(); ++k) {
      const auto& e = im["ellipses"][k];
      ratios.push_back({{"probability", e["probability"]},
                        {"semi_major_linear_over_mc", el[k]["semi_major_m"].get<double>() / e["semi_major_m"].get<double>()},
                        {"semi_minor_linear_over_mc", el[k]["semi_minor_m"].get<double>() / e["semi_minor_m"].get<double>()},
                        {"angle_linear_minus_mc_deg", el[k]["angle_deg"].get<double>() - e["angle_deg"].get<double>()}});
    }
    cmp["ellipses"] = ratios;
    const auto sdr = [&](const char* mcname, double lin) {
      const double m = mc["outcomes"][mcname]["sd"].get<double>();
      return m > 0 ? lin / m : 0.0;
    };
    cmp["sd_linear_over_mc"] = {{"downrange", sdr("downrange [m]", std::sqrt(l.var_down))},
                                {"crossrange", sdr("crossrange [m]", std::sqrt(l.var_cross))},
                                {"apogee", sdr("apogee [m]", std::sqrt(l.var_apogee))}};
    bool agree = true;
    for (const auto& [k, v] : cmp["sd_linear_over_mc"].items()) agree = agree && std::fabs(v.get<double>() - 1.0) <= 0.1;
    cmp["verdict"] = agree ? "linear and Monte Carlo standard deviations agree within 10 %"
                           : "linear and Monte Carlo disagree by more than 10 % in a standard deviation: the response "
                             "is non-linear over the dispersions (or the inputs interact); trust the Monte Carlo";
  }
  j["comparison"] = cmp;
  return j;
}

std::string linear_text(const json& lj) {
  std::string s = fmt::format("linear method: sd downrange {:.2f} m, crossrange {:.2f} m, apogee {:.2f} m\n",
                              lj["sd_m"]["downrange"].get<double>(), lj["sd_m"]["crossrange"].get<double>(),
                              lj["sd_m"]["apogee"].get<double>());
  const auto& c = lj["comparison"];
  if (c.contains("sd_linear_over_mc"))
    s += fmt::format("linear / Monte Carlo sd: downrange {:.3f}, crossrange {:.3f}, apogee {:.3f}; mean offset ({:.2f}, {:.2f}) m\n  {}\n",
                     c["sd_linear_over_mc"]["downrange"].get<double>(), c["sd_linear_over_mc"]["crossrange"].get<double>(),
                     c["sd_linear_over_mc"]["apogee"].get<double>(), c["mean_offset_m"][0].get<double>(),
                     c["mean_offset_m"][1].get<double>(), c["verdict"].get<std::string>());
  return s;
}

}  // namespace balsim::studies
