// balsim — counter-based random numbers for dispersion studies (docs/dispersion.md, "Random
// numbers").
//
// Every draw is a pure function of (seed, sample index i, stream j, draw k): the Philox4x32-10
// block cipher (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3", SC11; Random123)
// encrypts the counter {i_lo, i_hi, j, k} under the key {seed_lo, seed_hi}. So sample i has the
// same parameters whatever the thread count, process count, order or interruption.
//
// Distributions are our own, specified here, so that no standard-library implementation detail
// enters the numbers (std::normal_distribution's algorithm is unspecified):
//   uniform  u = (⌊r / 2^11⌋ + ½) · 2^-53 from one 64-bit word r: 53 random bits, u ∈ (0, 1);
//   normal   z = Φ⁻¹(u) by Wichura's algorithm AS 241 (PPND16, Appl. Statist. 37 (1988) 477),
//            relative accuracy about 1e-16; uses only +, −, ×, ÷, sqrt and log;
//   triangular, discrete: inverse CDF of u; truncated normal at ±kσ: rejection (draw k = 0, 1, …
//            of the same stream until |z| ≤ k; at most 10000 draws, k ≥ 0.01 required).
#pragma once

#include <cstdint>
#include <vector>

namespace balsim::studies {

/// The draws of one (seed, sample, stream): draw(k) is the k-th uniform of that stream.
class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t sample, std::uint32_t stream) noexcept
      : seed_(seed), sample_(sample), stream_(stream) {}
  /// The k-th uniform double in (0, 1) of this stream (two per Philox block).
  double uniform(std::uint32_t k) const noexcept;
  /// Next uniform (k = 0, 1, 2, … in call order).
  double next_uniform() noexcept { return uniform(next_++); }
  /// Next standard normal (Φ⁻¹ of the next uniform).
  double next_normal() noexcept;

 private:
  std::uint64_t seed_, sample_;
  std::uint32_t stream_;
  std::uint32_t next_ = 0;
};

/// Φ⁻¹(p) for 0 < p < 1 (AS 241, PPND16).
double normal_quantile(double p) noexcept;
/// Φ(x) = ½ erfc(−x/√2) (for statistics only, never for drawing samples).
double normal_cdf(double x) noexcept;

}  // namespace balsim::studies
