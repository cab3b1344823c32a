// balsim — the `dispersions:` section (include/balsim/io/dispersion_yaml.hpp, docs/dispersion.md).
#include "balsim/io/dispersion_yaml.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "vehicle_yaml_sections.hpp"
#include "yaml_reader.hpp"

namespace balsim {

using detail::MapReader;
using detail::YamlContext;
using studies::Distribution;

namespace {

const std::vector<std::string> kDists{"normal", "uniform", "triangular", "discrete"};

std::vector<double> number_list(MapReader& m, const std::string& key) {
  if (!m.has(key)) m.missing(key, "a list of numbers");
  const YAML::Node n = m.value(key);
  if (!n.IsSequence() || n.size() == 0) m.fail(key, "expected a non-empty list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(detail::scalar_number(m.ctx(), n[i], m.display(key) + "[" + std::to_string(i) + "]", "a number"));
  return out;
}

/// Exactly one of normal / uniform / triangular / discrete in `m` (which may hold other keys).
Distribution read_distribution(MapReader& m) {
  std::string which;
  for (const auto& d : kDists)
    if (m.has(d)) {
      if (!which.empty()) m.fail(d, "both '" + which + "' and '" + d + "'; expected one distribution");
      which = d;
    }
  if (which.empty()) m.missing("normal", "one distribution: " + detail::join(kDists));
  Distribution d;
  if (which == "normal") {
    auto n = m.map("normal", {"mean", "sigma", "truncate_sigma"}, true);
    d.kind = Distribution::Kind::Normal;
    d.mean = n->number("mean", 0.0, "a mean [the parameter's unit]");
    d.sigma = n->number("sigma", std::nullopt, "a standard deviation sigma >= 0");
    if (d.sigma < 0.0) n->fail("sigma", "sigma < 0; expected a standard deviation sigma >= 0");
    if (n->has("truncate_sigma")) {
      d.truncate_sigma = n->number("truncate_sigma", std::nullopt, "a truncation k (mean +- k sigma)");
      if (!(*d.truncate_sigma >= 0.01))
        n->fail("truncate_sigma", "a truncation at +-" + message_number(*d.truncate_sigma) +
                                      " sigma leaves nothing to draw; expected k >= 0.01");
    }
  } else if (which == "uniform") {
    auto u = m.map("uniform", {"low", "high"}, true);
    d.kind = Distribution::Kind::Uniform;
    d.low = u->number("low", std::nullopt, "the lower end");
    d.high = u->number("high", std::nullopt, "the upper end");
    if (d.high < d.low) u->fail("high", "high < low; expected low <= high");
  } else if (which == "triangular") {
    auto t = m.map("triangular", {"low", "mode", "high"}, true);
    d.kind = Distribution::Kind::Triangular;
    d.low = t->number("low", std::nullopt, "the lower end");
    d.mode = t->number("mode", std::nullopt, "the mode");
    d.high = t->number("high", std::nullopt, "the upper end");
    if (!(d.low <= d.mode && d.mode <= d.high)) t->fail("mode", "expected low <= mode <= high");
  } else {
    auto q = m.map("discrete", {"values", "probabilities"}, true);
    d.kind = Distribution::Kind::Discrete;
    d.values = number_list(*q, "values");
    d.probabilities = number_list(*q, "probabilities");
    if (d.probabilities.size() != d.values.size())
      q->fail("probabilities", "expected one probability per value (" + std::to_string(d.values.size()) + ")");
    double sum = 0.0;
    for (double p : d.probabilities) {
      if (p < 0.0) q->fail("probabilities", "a negative probability; expected probabilities >= 0");
      sum += p;
    }
    if (std::fabs(sum - 1.0) > 1e-9)  // room for decimal rounding of the written numbers only
      q->fail("probabilities", "they sum to " + message_number(sum) + "; expected a sum of 1");
  }
  return d;
}

/// A mapping {normal: ...} (etc.) under `key` of `parent`, or nullopt when absent.
std::optional<Distribution> optional_distribution(MapReader& parent, const std::string& key) {
  if (!parent.has(key)) return std::nullopt;
  auto m = parent.map(key, kDists, true);
  return read_distribution(*m);
}

double probability(MapReader& m, const std::string& key) {
  const double p = m.number(key, 0.0, "a probability in [0, 1]");
  if (p < 0.0 || p > 1.0) m.fail(key, "expected a probability in [0, 1]");
  return p;
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, 0, 0, "", "cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

studies::DispersionSpec parse_dispersions(const std::string& text, const std::string& source_name,
                                          const Vehicle& nominal) {
  const YAML::Node doc = load_yaml_document(text, source_name);
  YamlContext ctx(source_name);
  if (!doc.IsMap()) ctx.fail(doc.IsNull() ? YAML::Mark() : doc.Mark(), "", "expected a mapping with 'dispersions:'");
  MapReader top = MapReader::any_keys(ctx, doc, YAML::Mark(), "", "");
  auto ds = top.map("dispersions", {"parameters", "wind", "atmosphere", "failures"}, true);
  studies::DispersionSpec spec;
  spec.source = source_name;
  spec.fingerprint = YAML::Dump(top.value("dispersions"));

  if (ds->has("parameters")) {
    const YAML::Node list = ds->value("parameters");
    if (!list.IsSequence()) ds->fail("parameters", "expected a list of {path: ..., <distribution>: {...}}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = "dispersions.parameters[" + std::to_string(i) + "]";
      MapReader m(ctx, list[i], list[i].Mark(), p, p, {"path", "normal", "uniform", "triangular", "discrete", "apply"});
      studies::Parameter par;
      par.path = m.string("path", std::nullopt);
      const YAML::Mark mk = m.value("path").Mark();
      par.line = mk.line + 1;
      par.column = mk.column + 1;
      std::string why;
      par.access = studies::compile_parameter(nominal, par.path, &why);  // once per study
      if (!par.access) m.fail("path", "'" + par.path + "': " + why);
      for (const auto& q : spec.parameters)
        if (q.path == par.path) m.fail("path", "'" + par.path + "' dispersed twice; expected each path once");
      par.apply = static_cast<studies::Apply>(m.choice("apply", {"offset", "relative", "absolute"}, 0));
      par.dist = read_distribution(m);
      par.nominal = par.access->get(nominal);
      if (par.apply == studies::Apply::Relative && par.nominal == 0.0)
        m.fail("apply", "relative to a nominal value of 0 disperses nothing; expected apply: offset");
      spec.parameters.push_back(std::move(par));
    }
  }
  if (auto w = ds->map("wind", {"scale", "rotation_deg", "level_sigma_mps", "level_correlation"}, false)) {
    spec.wind.scale = optional_distribution(*w, "scale");
    spec.wind.rotation_deg = optional_distribution(*w, "rotation_deg");
    spec.wind.level_sigma_mps = w->number("level_sigma_mps", 0.0, "a standard deviation [m/s] >= 0");
    if (spec.wind.level_sigma_mps < 0.0) w->fail("level_sigma_mps", "sigma < 0; expected >= 0");
    spec.wind.level_correlation = w->number("level_correlation", 0.0, "a correlation in [0, 1)");
    if (!(spec.wind.level_correlation >= 0.0 && spec.wind.level_correlation < 1.0))
      w->fail("level_correlation", "expected a correlation between neighbouring levels in [0, 1)");
    if (spec.wind.active() && nominal.wind.alt_m.empty())
      ds->fail("wind", "the vehicle has no wind profile to disperse; expected environment.wind rows in the vehicle");
  }
  if (auto a = ds->map("atmosphere", {"dT_pct", "dp_pct"}, false)) {
    spec.atmosphere.temperature_pct = optional_distribution(*a, "dT_pct");
    spec.atmosphere.pressure_pct = optional_distribution(*a, "dp_pct");
  }
  if (ds->has("failures")) {
    const YAML::Node list = ds->value("failures");
    if (!list.IsSequence()) ds->fail("failures", "expected a list of {stage: ..., no_ignition_probability: ...}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string p = "dispersions.failures[" + std::to_string(i) + "]";
      MapReader m(ctx, list[i], list[i].Mark(), p, p, {"stage", "no_ignition_probability", "early_burnout_probability"});
      studies::FailureModes f;
      const std::string st = m.string("stage", std::nullopt);
      bool found = false;
      for (std::size_t k = 0; k < nominal.stages.size(); ++k)
        if (nominal.stages[k].name == st || std::to_string(k) == st) {
          f.stage = k;
          found = true;
        }
      if (!found) m.fail("stage", "no stage '" + st + "'; expected a stage name or index 0.." +
                                       std::to_string(nominal.stages.size() - 1));
      for (const auto& g : spec.failures)
        if (g.stage == f.stage) m.fail("stage", "stage '" + st + "' given twice; expected each stage once");
      f.no_ignition_probability = probability(m, "no_ignition_probability");
      f.early_burnout_probability = probability(m, "early_burnout_probability");
      spec.failures.push_back(f);
    }
  }
  return spec;
}

}  // namespace balsim
