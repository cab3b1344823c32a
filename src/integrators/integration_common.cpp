#include "integration_common.hpp"

#include "balsim/integrators/recycler.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <numeric>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "balsim/error.hpp"

namespace balsim::detail {

void validate_problem(const Problem& p) {
  if (p.system == nullptr) throw std::invalid_argument("integrator: Problem::system is null");
  if (p.y0.size() != p.system->size())
    throw std::invalid_argument("integrator: y0 has " + std::to_string(p.y0.size()) +
                                " components, the system " + std::to_string(p.system->size()));
  if (p.system->size() == 0) throw std::invalid_argument("integrator: empty system");
  if (!std::isfinite(p.t0) || !std::isfinite(p.t_end) || !(p.t_end >= p.t0))
    throw std::invalid_argument("integrator: need finite t0 <= t_end");
  if (!(p.sample_dt >= 0.0)) throw std::invalid_argument("integrator: sample_dt < 0");
  for (const auto& e : p.state_events)
    if (!e.g) throw std::invalid_argument("integrator: state event '" + e.name + "' has no g");
  if (p.g_all && !p.state_events.empty()) {
    // The batched form must be the individual g's, value for value: checked once, at the start.
    Branch b;
    b.mode = p.mode0;
    std::array<double, 32> small;  // no allocation for up to 32 events (a flight has 9 + kinks)
    std::vector<double> big;
    if (p.state_events.size() > small.size()) big.resize(p.state_events.size());
    const Vec all = big.empty() ? Vec(small.data(), p.state_events.size()) : Vec(big);
    event_values(p, p.t0, p.y0, b, all);
    for (std::size_t i = 0; i < all.size(); ++i) {
      const double gi = p.state_events[i].g(p.t0, p.y0, b);
      if (!(gi == all[i] || (std::isnan(gi) && std::isnan(all[i]))))
        throw std::invalid_argument("integrator: Problem::g_all differs from state event '" +
                                    p.state_events[i].name + "' at t0");
    }
  }
  for (const auto& e : p.time_events)
    if (!std::isfinite(e.t))
      throw std::invalid_argument("integrator: time event '" + e.name + "' at non-finite t");
}

void validate_shared_evaluation(const Problem& p, SharedEvaluation& s, std::vector<double>& scratch) {
  Branch b;
  b.mode = p.mode0;
  const std::size_t n = p.y0.size(), m = p.state_events.size();
  scratch.resize(2 * (n + m));
  const Vec a(scratch.data(), n), c(scratch.data() + n, n);
  const Vec ga(scratch.data() + 2 * n, m), gc(scratch.data() + 2 * n + m, m);
  p.system->rhs(p.t0, p.y0, a, b);
  s.rhs(p.t0, p.y0, c, b);
  event_values(p, p.t0, p.y0, b, ga);
  s.events(p.t0, p.y0, b, gc);
  const auto same = [](Vec x, Vec y) { return std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0; };
  if (!same(a, c)) throw std::invalid_argument("integrator: Problem::shared_evaluation's rhs differs from the system's at t0");
  if (!same(ga, gc))
    throw std::invalid_argument("integrator: Problem::shared_evaluation's events differ from the state events at t0");
}

void absolute_tolerance(const Problem& p, double atol, const std::optional<AbsTolGroups>& groups,
                        AbsTolerance& out) {
  out.per_component.clear();
  out.uniform = atol;
  if (!groups) return;
  if (groups->is_uniform()) {
    out.uniform = groups->position_m;
    return;
  }
  if (p.state_groups.size() != p.y0.size())
    throw std::invalid_argument("integrator: per-group absolute tolerances need Problem::state_groups");
  out.per_component.resize(p.y0.size());
  for (std::size_t i = 0; i < p.y0.size(); ++i) out.per_component[i] = groups->of(p.state_groups[i]);
}

void validate_atol_groups(const std::optional<AbsTolGroups>& g, const char* prefix) {
  if (!g) return;
  const std::pair<const char*, double> all[] = {{"position_m", g->position_m},
                                                {"velocity_mps", g->velocity_mps},
                                                {"rate_radps", g->rate_radps},
                                                {"attitude", g->attitude},
                                                {"propellant_kg", g->propellant_kg}};
  for (const auto& [name, v] : all)
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(std::string(prefix) + ".atol." + name, "must be finite and >= 0");
}

std::vector<const TimeEvent*> sorted_time_events(const Problem& p) {
  std::vector<const TimeEvent*> out;
  sorted_time_events(p, out);
  return out;
}

void sorted_time_events(const Problem& p, std::vector<const TimeEvent*>& out) {
  out.clear();
  reserve_with_headroom(out, p.time_events.size());
  for (const auto& e : p.time_events)
    if (e.t >= p.t0 && e.t <= p.t_end) out.push_back(&e);
  // Insertion sort: stable (input order kept for ties) and free of temporary buffers; the
  // lists are short (ignitions, burnouts and thrust-table breakpoints).
  for (std::size_t i = 1; i < out.size(); ++i)
    for (std::size_t j = i; j > 0 && out[j]->t < out[j - 1]->t; --j) std::swap(out[j], out[j - 1]);
}

double same_time_tolerance(double a, double b) noexcept {
  return 8.0 * std::numeric_limits<double>::epsilon() *
         std::max({std::abs(a), std::abs(b), 1.0});
}

SampleGrid::SampleGrid(double t0, double t_end, double dt) : t0_(t0), t_end_(t_end), dt_(dt) {
  if (dt > 0.0) k_max_ = static_cast<long>(std::floor((t_end - t0) / dt + 1e-9));
}

double SampleGrid::next() const noexcept {
  return std::min(t0_ + static_cast<double>(k_) * dt_, t_end_);
}

void Emitter::remember(double t, ConstVec y, int mode) {
  if (!(t >= last_t_)) return;
  last_t_ = t;
  last_y_->assign(y.begin(), y.end());
  last_mode_ = mode;
}

void Emitter::record(RecordKind kind, double t, ConstVec y, int mode, const SuppliedTerms* held) {
  remember(t, y, mode);
  if (rec_) rec_(Record{kind, t, y, mode, nullptr, held});
}

void Emitter::event(const std::string& name, double t, ConstVec y, int mode) {
  remember(t, y, mode);
  if (spare_ != nullptr) {  // into a recycled EventHit: its name and state keep their storage
    EventHit& h = spare_->next(hits_);
    h.name = name;
    h.t = t;
    h.y.assign(y.begin(), y.end());
  } else {
    hits_.push_back(EventHit{name, t, std::vector<double>(y.begin(), y.end())});
  }
  if (rec_) rec_(Record{RecordKind::Event, t, y, mode, &name});
}

double project_measured(const OdeSystem& sys, Vec y, Vec scratch) {
  std::copy(y.begin(), y.end(), scratch.begin());
  sys.project(y);
  double s = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) s += (y[i] - scratch[i]) * (y[i] - scratch[i]);
  return std::sqrt(s);
}

bool crosses(Direction d, double g_lo, double g_hi) noexcept {
  const bool rising = g_lo < 0.0 && g_hi >= 0.0;
  const bool falling = g_lo > 0.0 && g_hi <= 0.0;
  switch (d) {
    case Direction::Rising: return rising;
    case Direction::Falling: return falling;
    case Direction::Either: return rising || falling;
  }
  return false;
}

std::string largest_weighted_errors(const Problem& p, ConstVec local_error, ConstVec weight) {
  const std::size_t n = std::min(local_error.size(), weight.size());
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  const auto werr = [&](std::size_t i) { return std::abs(local_error[i] * weight[i]); };
  const std::size_t k = std::min<std::size_t>(3, n);
  std::partial_sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k), idx.end(),
                    [&](std::size_t a, std::size_t b) { return werr(a) > werr(b); });
  std::string s = "largest weighted local errors:";
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t i = idx[j];
    const std::string name = i < p.state_names.size() ? p.state_names[i] : "y[" + std::to_string(i) + "]";
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s e*w = %.3g (e = %.3g)%s", name.c_str(), werr(i), local_error[i],
                  j + 1 < k ? "," : "");
    s += buf;
  }
  return s;
}

}  // namespace balsim::detail
