// Statistics of the dispersion studies against closed forms (include/balsim/studies/stats.hpp):
// binomial probabilities, the order-statistic and Wilks ranks, χ² ellipse coverage and CEP of a
// synthetic linear model with normal inputs, percentiles of known distributions and the
// variance shares of a known linear model. Every draw is seeded (Philox), so each test is
// deterministic; the bands are wide enough that a correct implementation fails them with a
// probability far below 1e-3 for ANY seed (see each comment), and narrow enough to catch a
// wrong formula (e.g. raw 1/2/3 σ ellipses, which hold 39/86/99 %).
#define BOOST_TEST_MODULE stats
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "balsim/studies/random.hpp"
#include "balsim/studies/stats.hpp"

using namespace balsim::studies;

BOOST_AUTO_TEST_CASE(binomial_cdf_closed_forms) {
  // P(B ≤ 0) = (1 − p)^n; P(B ≤ n − 1) = 1 − p^n; symmetric p = 0.5, n = 10: P(B ≤ 4) = 386/1024.
  BOOST_TEST(binomial_cdf(0, 20, 0.1) == std::pow(0.9, 20), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(binomial_cdf(851, 852, 0.9973) == 1.0 - std::pow(0.9973, 852), boost::test_tools::tolerance(1e-10));
  BOOST_TEST(binomial_cdf(4, 10, 0.5) == 386.0 / 1024.0, boost::test_tools::tolerance(1e-13));
}

BOOST_AUTO_TEST_CASE(wilks_needs_852_runs_for_99_73_at_90) {
  // The figure: the maximum of n runs bounds the 99.73 % quantile at 90 % confidence
  // iff 1 − 0.9973^n ≥ 0.9, i.e. n ≥ ln(0.1)/ln(0.9973) = 851.6.
  BOOST_TEST(!wilks_rank(851, 0.9973, 0.90).has_value());
  BOOST_TEST(*wilks_rank(852, 0.9973, 0.90) == 852);
  // n = 10000: the rank is the smallest k with P(Bin(10000, 0.9973) ≤ k − 1) ≥ 0.9; the normal
  // approximation puts it near 9973 + 1.28·√(10000·0.9973·0.0027) ≈ 9979.6; exact: 9980.
  const long k = *wilks_rank(10000, 0.9973, 0.90);
  BOOST_TEST(binomial_cdf(k - 1, 10000, 0.9973) >= 0.90);
  BOOST_TEST(binomial_cdf(k - 2, 10000, 0.9973) < 0.90);
  BOOST_TEST(std::abs(k - 9980) <= 1);
}

BOOST_AUTO_TEST_CASE(median_rank_interval_of_small_sample) {
  // n = 10, median: the classic distribution-free 95 % interval is [X_(2), X_(9)]
  // (P(2 ≤ B ≤ 8) = 1 − 2·11/1024 = 0.9785; [X_(3), X_(8)] would give only 0.891).
  const RankInterval r = quantile_ranks(10, 0.5, 0.95);
  BOOST_TEST(*r.lo == 2);
  BOOST_TEST(*r.hi == 9);
  // An extreme quantile with too few samples has no upper side.
  BOOST_TEST(!quantile_ranks(100, 0.99865, 0.95).hi.has_value());
}

BOOST_AUTO_TEST_CASE(normal_quantile_against_known_values) {
  // Tabulated values (Abramowitz & Stegun 26.2: Φ⁻¹(0.975) = 1.959963984540054; Φ(3) =
  // 0.9986501019683699; Φ(−6) = 9.865876450376946e-10). AS 241 claims ~1e-16 relative; the
  // 1e-12 tolerances leave room for the 16 digits of the tabulated arguments.
  BOOST_TEST(normal_quantile(0.975) == 1.959963984540054, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(normal_quantile(0.5) == 0.0);
  BOOST_TEST(normal_quantile(0.9986501019683699) == 3.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(normal_quantile(9.865876450376946e-10) == -6.0, boost::test_tools::tolerance(1e-12));
  for (double p = 0.001; p < 1.0; p += 0.0137)  // inverse of erfc to its double accuracy
    BOOST_TEST(normal_cdf(normal_quantile(p)) == p, boost::test_tools::tolerance(1e-13));
}

namespace {
std::vector<double> normals(std::uint64_t seed, std::uint32_t stream, std::size_t n) {
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) {
    Stream s(seed, i, stream);
    z[i] = s.next_normal();
  }
  return z;
}
}  // namespace

BOOST_AUTO_TEST_CASE(ellipse_coverage_and_cep_of_a_linear_model) {
  // Impact = A·x with x ~ N(0, I₂): a correlated bivariate normal. The χ²₂-scaled ellipses must
  // hold 50/90/99/99.73 % of the points. n = 20000: the binomial σ of a fraction is
  // √(P(1−P)/n) ≤ 0.0036; we require |inside − P| < 5σ (a correct implementation fails this
  // with probability < 1e-6 per level) — raw 1/2/3 σ ellipses (39/86/99 %) would fail it.
  const std::size_t n = 20000;
  const auto z1 = normals(11, 0, n), z2 = normals(11, 1, n);
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 100.0 + 30.0 * z1[i] + 10.0 * z2[i];
    y[i] = -50.0 + 5.0 * z1[i] + 12.0 * z2[i];
  }
  const std::vector<double> P = {0.5, 0.9, 0.99, 0.9973};
  const Impact2D im = impact_stats(x, y, P, 0.95);
  BOOST_TEST(im.mean_x == 100.0, boost::test_tools::tolerance(0.01));  // 5 σ/√n of 31.6 m ≈ 1.1 m
  BOOST_TEST(im.cxx == 1000.0, boost::test_tools::tolerance(0.05));     // var: 5·√(2/n) = 5 %
  BOOST_TEST(im.cxy == 270.0, boost::test_tools::tolerance(0.1));
  for (const auto& e : im.ellipses) {
    const double sd = std::sqrt(e.probability * (1 - e.probability) / static_cast<double>(n));
    BOOST_TEST(std::abs(e.inside - e.probability) < 5 * sd);
    BOOST_TEST(e.inside_lo <= e.inside);
    BOOST_TEST(e.inside <= e.inside_hi);
  }
  // k = √(−2 ln(1 − P)): 1.17741 for 50 %, 3.43935 for 99.73 %.
  BOOST_TEST(im.ellipses[0].k == std::sqrt(2.0 * std::log(2.0)), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(im.ellipses[3].k == 3.4393, boost::test_tools::tolerance(1e-4));
}

BOOST_AUTO_TEST_CASE(cep_of_circular_normal_inside_its_interval) {
  // Circular normal σ = 20 m: CEP = σ √(2 ln 2) = 23.548 m (Rayleigh median). Across 20 seeds
  // the 95 % interval must contain it in ≥ 15 (Bin(20, 0.95) ≤ 14 has probability 3e-4), and
  // its half-width must be a few % at n = 4000 (≈ 1.96·σ_median/CEP ≈ 2.4 %).
  const double truth = 20.0 * std::sqrt(2.0 * std::log(2.0));
  int inside = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto a = normals(seed, 0, 4000), b = normals(seed, 1, 4000);
    std::vector<double> x(4000), y(4000);
    for (std::size_t i = 0; i < 4000; ++i) {
      x[i] = 20.0 * a[i];
      y[i] = 20.0 * b[i];
    }
    const Impact2D im = impact_stats(x, y, {0.5}, 0.95);
    inside += (*im.cep_lo <= truth && truth <= *im.cep_hi) ? 1 : 0;
    BOOST_TEST((*im.cep_hi - *im.cep_lo) / truth < 0.08);
  }
  BOOST_TEST(inside >= 15);
}

BOOST_AUTO_TEST_CASE(percentiles_of_uniform_and_normal) {
  // U(0, 1): the p-quantile is p; N(0, 1): Φ⁻¹(p). The 95 % order-statistic interval of every
  // reported percentile must contain the truth (each fails with probability ≤ 5 %; 12 checks:
  // we allow at most 2 misses, P(≥ 3 misses) < 2 %, for this fixed seed it is 0 or 1).
  const std::vector<double> ps = {0.01, 0.05, 0.5, 0.95, 0.99, 0.99865};
  std::vector<double> u(5000), z = normals(5, 2, 5000);
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = Stream(5, i, 3).uniform(0);
  const Summary1D su = summarize(u, ps, 0.95), sz = summarize(z, ps, 0.95);
  int misses = 0;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const double tu = ps[k], tz = normal_quantile(ps[k]);
    misses += (su.percentiles[k].lo && su.percentiles[k].hi && *su.percentiles[k].lo <= tu && tu <= *su.percentiles[k].hi) ? 0 : 1;
    misses += (sz.percentiles[k].lo && sz.percentiles[k].hi && *sz.percentiles[k].lo <= tz && tz <= *sz.percentiles[k].hi) ? 0 : 1;
  }
  BOOST_TEST(misses <= 2);
  BOOST_TEST(su.mean == 0.5, boost::test_tools::tolerance(0.01));  // 5 σ/√n = 0.02 abs → 4 % rel bound; 1 % here
  BOOST_TEST(su.sd == 1.0 / std::sqrt(12.0), boost::test_tools::tolerance(0.02));
}

BOOST_AUTO_TEST_CASE(variance_shares_of_known_linear_model) {
  // y = 3 x1 + 1 x2 + 0 x3 + noise(0.1), x ~ N(0, 1) independent: shares 9/10.01, 1/10.01, 0.
  const std::size_t n = 5000;
  const auto a = normals(9, 0, n), b = normals(9, 1, n), c = normals(9, 2, n), e = normals(9, 3, n);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = 3 * a[i] + b[i] + 0.1 * e[i];
  const Regression r = variance_shares({a, b, c}, {"a", "b", "c"}, y);
  BOOST_TEST(r.shares[0].name == "a");
  BOOST_TEST(r.shares[0].share == 9.0 / 10.01, boost::test_tools::tolerance(0.05));  // sampling of var(x) ~ 2 %
  BOOST_TEST(r.shares[1].share == 1.0 / 10.01, boost::test_tools::tolerance(0.1));
  BOOST_TEST(r.shares[2].share < 1e-3);
  BOOST_TEST(r.r2 == 10.0 / 10.01, boost::test_tools::tolerance(1e-3));
  BOOST_TEST(r.shares[0].coefficient == 3.0, boost::test_tools::tolerance(0.01));
}
