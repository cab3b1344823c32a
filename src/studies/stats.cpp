// balsim — dispersion statistics (see include/balsim/studies/stats.hpp).
#include "balsim/studies/stats.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "balsim/studies/random.hpp"

namespace balsim::studies {

namespace {

/// cdf[k] = P(B ≤ k), k = 0 … n, for B ~ Bin(n, p): pmf terms from lgamma in log space,
/// normalised by their sum (so the rounding of the sum cancels). O(n).
std::vector<double> binomial_cdf_table(long n, double p) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
  if (p <= 0.0 || p >= 1.0) {
    std::fill(c.begin(), c.end(), p <= 0.0 ? 1.0 : 0.0);
    c.back() = 1.0;
    return c;
  }
  const double lp = std::log(p), lq = std::log1p(-p), lgn = std::lgamma(static_cast<double>(n) + 1.0);
  std::vector<double> lpmf(c.size());
  double mx = -1e300;
  for (long i = 0; i <= n; ++i) {
    const auto di = static_cast<double>(i);
    lpmf[static_cast<std::size_t>(i)] = lgn - std::lgamma(di + 1.0) - std::lgamma(static_cast<double>(n - i) + 1.0) +
                                        di * lp + static_cast<double>(n - i) * lq;
    mx = std::max(mx, lpmf[static_cast<std::size_t>(i)]);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    sum += std::exp(lpmf[i] - mx);
    c[i] = sum;
  }
  for (double& v : c) v /= sum;
  return c;
}

}  // namespace

double binomial_cdf(long k, long n, double p) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  return binomial_cdf_table(n, p)[static_cast<std::size_t>(k)];
}

double quantile_sorted(const std::vector<double>& s, double p) {
  if (s.empty()) throw std::invalid_argument("quantile of no data");
  const double h = (static_cast<double>(s.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - static_cast<double>(lo)) * (s[hi] - s[lo]);
}

RankInterval quantile_ranks(long n, double p, double conf) {
  const double tail = 0.5 * (1.0 - conf);
  const std::vector<double> cdf = binomial_cdf_table(n, p);
  const auto F = [&](long k) { return k < 0 ? 0.0 : k >= n ? 1.0 : cdf[static_cast<std::size_t>(k)]; };
  RankInterval r;
  // lo: the largest l with P(B ≤ l − 1) ≤ tail; hi: the smallest u with P(B ≤ u − 1) ≥ 1 − tail.
  // Then P(l ≤ B ≤ u − 1) ≥ 1 − 2·tail = conf, and X_(l) ≤ ξ_p ≤ X_(u) with that probability.
  long l = n;
  while (l >= 1 && F(l - 1) > tail) --l;
  if (l >= 1) r.lo = l;
  long u = 1;
  while (u <= n && F(u - 1) < 1.0 - tail) ++u;
  if (u <= n) r.hi = u;
  return r;
}

std::optional<long> wilks_rank(long n, double P, double conf) {
  const std::vector<double> cdf = binomial_cdf_table(n, P);
  // X_(k) ≥ ξ_P exactly when fewer than k samples fall below ξ_P: P(B ≤ k − 1) with B ~ Bin(n, P).
  for (long k = 1; k <= n; ++k)
    if ((k - 1 >= n ? 1.0 : cdf[static_cast<std::size_t>(k - 1)]) >= conf) return k;
  return std::nullopt;
}

Summary1D summarize(std::vector<double> x, const std::vector<double>& ps, double conf) {
  Summary1D s;
  s.n = static_cast<long>(x.size());
  if (x.empty()) return s;
  std::sort(x.begin(), x.end());
  s.min = x.front();
  s.max = x.back();
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
  if (x.size() > 1) {
    const double h = normal_quantile(0.5 + 0.5 * conf) * s.sd / std::sqrt(static_cast<double>(x.size()));
    s.mean_lo = s.mean - h;
    s.mean_hi = s.mean + h;
  }
  for (double p : ps) {
    Percentile q;
    q.p = p;
    q.value = quantile_sorted(x, p);
    const RankInterval r = quantile_ranks(s.n, p, conf);
    if (r.lo) q.lo = x[static_cast<std::size_t>(*r.lo - 1)];
    if (r.hi) q.hi = x[static_cast<std::size_t>(*r.hi - 1)];
    s.percentiles.push_back(q);
  }
  return s;
}

std::pair<double, double> wilson(long k, long n, double conf) {
  const double z = normal_quantile(0.5 + 0.5 * conf), nn = static_cast<double>(n);
  const double ph = static_cast<double>(k) / nn, z2 = z * z;
  const double c = (ph + z2 / (2 * nn)) / (1 + z2 / nn);
  const double h = z * std::sqrt(ph * (1 - ph) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, c - h), std::min(1.0, c + h)};
}

Ellipse ellipse_of(double cxx, double cxy, double cyy, double P) {
  Ellipse e;
  e.probability = P;
  e.k = std::sqrt(-2.0 * std::log1p(-P));  // √χ²₂(P)
  const double tr = 0.5 * (cxx + cyy), d = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double l1 = tr + d, l2 = std::max(0.0, tr - d);
  e.semi_major_m = e.k * std::sqrt(l1);
  e.semi_minor_m = e.k * std::sqrt(l2);
  e.angle_deg = 0.5 * std::atan2(2.0 * cxy, cxx - cyy) * 180.0 / std::numbers::pi;
  return e;
}

Impact2D impact_stats(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& probabilities, double conf) {
  Impact2D r;
  const std::size_t n = x.size();
  if (n < 3 || y.size() != n) throw std::invalid_argument("impact statistics need at least 3 points");
  r.n = static_cast<long>(n);
  for (std::size_t i = 0; i < n; ++i) {
    r.mean_x += x[i];
    r.mean_y += y[i];
  }
  r.mean_x /= static_cast<double>(n);
  r.mean_y /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - r.mean_x, dy = y[i] - r.mean_y;
    r.cxx += dx * dx;
    r.cxy += dx * dy;
    r.cyy += dy * dy;
  }
  const double m = static_cast<double>(n - 1);
  r.cxx /= m;
  r.cxy /= m;
  r.cyy /= m;
  const double det = r.cxx * r.cyy - r.cxy * r.cxy;
  if (!(det > 0.0)) throw std::invalid_argument("the impact points lie on a line (singular covariance)");
  std::vector<double> d2(n), rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - r.mean_x, dy = y[i] - r.mean_y;
    d2[i] = (r.cyy * dx * dx - 2.0 * r.cxy * dx * dy + r.cxx * dy * dy) / det;  // Mahalanobis²
    rad[i] = std::hypot(dx, dy);
  }
  for (double P : probabilities) {
    Ellipse e = ellipse_of(r.cxx, r.cxy, r.cyy, P);
    const long k = static_cast<long>(std::count_if(d2.begin(), d2.end(), [&](double v) { return v <= e.k * e.k; }));
    e.inside = static_cast<double>(k) / static_cast<double>(n);
    std::tie(e.inside_lo, e.inside_hi) = wilson(k, r.n, conf);
    r.ellipses.push_back(e);
  }
  const Summary1D c = summarize(rad, {0.5}, conf);
  r.cep_m = c.percentiles[0].value;
  r.cep_lo = c.percentiles[0].lo;
  r.cep_hi = c.percentiles[0].hi;
  return r;
}

Regression variance_shares(const std::vector<std::vector<double>>& X, const std::vector<std::string>& names,
                           const std::vector<double>& y) {
  Regression out;
  const std::size_t n = y.size();
  std::vector<std::size_t> used;
  for (std::size_t j = 0; j < X.size(); ++j) {
    const auto [lo, hi] = std::minmax_element(X[j].begin(), X[j].end());
    if (lo != X[j].end() && *hi > *lo) used.push_back(j);
  }
  if (n < used.size() + 2) return out;
  const auto mean_sd = [](const std::vector<double>& v) {
    const double m = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    double s = 0.0;
    for (double a : v) s += (a - m) * (a - m);
    return std::pair{m, std::sqrt(s / static_cast<double>(v.size() - 1))};
  };
  const auto [my, sy] = mean_sd(y);
  if (!(sy > 0.0)) return out;
  // Standardised columns keep the least-squares problem well conditioned.
  Eigen::MatrixXd A(n, used.size());
  std::vector<std::pair<double, double>> ms;
  for (std::size_t c = 0; c < used.size(); ++c) {
    ms.push_back(mean_sd(X[used[c]]));
    for (std::size_t i = 0; i < n; ++i) A(i, c) = (X[used[c]][i] - ms[c].first) / ms[c].second;
  }
  Eigen::VectorXd b(n);
  for (std::size_t i = 0; i < n; ++i) b(i) = (y[i] - my) / sy;
  const Eigen::VectorXd beta = A.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd res = b - A * beta;
  out.r2 = 1.0 - res.squaredNorm() / b.squaredNorm();
  for (std::size_t c = 0; c < used.size(); ++c)
    out.shares.push_back({names[used[c]], beta(c) * sy / ms[c].second, beta(c) * beta(c)});
  std::sort(out.shares.begin(), out.shares.end(), [](const Share& a, const Share& b2) { return a.share > b2.share; });
  return out;
}

}  // namespace balsim::studies
