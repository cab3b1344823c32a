// balsim — statistics of a dispersion study (docs/dispersion.md, "Statistics").
//
//   Percentiles: Hyndman–Fan type 7 (linear interpolation between order statistics, numpy's
//     default). Their confidence interval is distribution-free: [X_(l), X_(u)] with ranks from
//     the binomial B ~ Bin(n, p): P(l ≤ B ≤ u − 1) ≥ conf (equal tails); a side that does not
//     exist for this n is reported as missing (the sample is too small for it).
//   Impact ellipses: mean μ and covariance S (n − 1) of the impact points; the ellipse
//     (x − μ)ᵀ S⁻¹ (x − μ) ≤ k² holds probability P of a bivariate normal for
//     k² = χ²₂(P) = −2 ln(1 − P) (so 1, 2, 3 σ hold only 39.3, 86.5, 98.9 %). The empirical
//     fraction inside is reported with a Wilson score interval.
//   CEP: the median radial miss distance from the mean point of impact, with its order-statistic
//     interval.
//   Wilks: the smallest rank k with P(Bin(n, P) ≤ k − 1) ≥ conf makes X_(k) an upper bound of the
//     P-quantile at confidence conf; for P = 99.73 %, conf = 90 % the maximum (k = n) needs
//     n ≥ 852.
//   Variance shares: least squares of an outcome on the drawn parameters (with intercept);
//     share_j = β_j² var(x_j) / var(y) (exact shares for independent inputs; they sum to R²
//     minus the covariance terms of correlated inputs).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace balsim::studies {

/// P(B ≤ k) for B ~ Bin(n, p) (k < 0 → 0).
double binomial_cdf(long k, long n, double p);

/// Type-7 quantile of sorted data.
double quantile_sorted(const std::vector<double>& sorted, double p);

struct RankInterval {
  std::optional<long> lo, hi;  ///< 1-based ranks; missing when n is too small for that side
};
/// Order-statistic ranks of a two-sided `conf` interval for the p-quantile of n samples.
RankInterval quantile_ranks(long n, double p, double conf);

/// Smallest rank k (1-based) whose order statistic bounds the P-quantile from above at
/// confidence conf; nullopt when even the maximum does not (n too small).
std::optional<long> wilks_rank(long n, double P, double conf);

struct Percentile {
  double p = 0.0, value = 0.0;
  std::optional<double> lo, hi;
};

struct Summary1D {
  long n = 0;
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;
  std::optional<double> mean_lo, mean_hi;  ///< mean ± 1.96 σ/√n
  std::vector<Percentile> percentiles;
};
Summary1D summarize(std::vector<double> x, const std::vector<double>& ps, double conf);

struct Ellipse {
  double probability = 0.0;   ///< P of a bivariate normal inside
  double k = 0.0;             ///< √χ²₂(P)
  double semi_major_m = 0.0, semi_minor_m = 0.0;
  double angle_deg = 0.0;     ///< of the major axis, from x towards y
  double inside = 0.0;        ///< empirical fraction of the points inside
  double inside_lo = 0.0, inside_hi = 0.0;  ///< Wilson interval at the study's confidence
};

struct Impact2D {
  long n = 0;
  double mean_x = 0.0, mean_y = 0.0;
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;
  std::vector<Ellipse> ellipses;
  double cep_m = 0.0;
  std::optional<double> cep_lo, cep_hi;
};
/// Needs n ≥ 3 and a non-singular covariance (std::invalid_argument otherwise).
Impact2D impact_stats(const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& probabilities, double conf);
/// The ellipse of covariance (cxx, cxy, cyy) holding P (semi-axes, angle; inside fields 0).
Ellipse ellipse_of(double cxx, double cxy, double cyy, double P);

/// Wilson score interval of a proportion k/n at confidence conf.
std::pair<double, double> wilson(long k, long n, double conf);

struct Share {
  std::string name;
  double coefficient = 0.0;  ///< β_j [outcome unit per parameter unit]
  double share = 0.0;        ///< β_j² var(x_j) / var(y)
};
struct Regression {
  double r2 = 0.0;
  std::vector<Share> shares;  ///< sorted, largest first; constant parameters left out
};
/// y on the columns of X (X[j] is parameter j over the samples).
Regression variance_shares(const std::vector<std::vector<double>>& X, const std::vector<std::string>& names,
                           const std::vector<double>& y);

}  // namespace balsim::studies
