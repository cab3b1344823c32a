// balsim — named accuracy presets for the adaptive integrators (`--accuracy`), chosen from the
// measured table in docs/integrators.md ("Accuracy presets"; bench/bench_accuracy.cpp) on the
// shipped vehicles robot9, mk66 and crv7_bats against CVODE at rtol = atol = 1e-13:
//
//   name        claim (every shipped vehicle)              cvode                     erk
//   dispersion  impact-point error <= 1 m                   rtol 1e-6, atol groups    rtol 1e-5, atol groups,
//                                                                                     Cash–Karp 5(4)
//   reference   position error <= 1 mm along the flight     rtol 1e-10, atol 1e-8     rtol 1e-9, atol groups
//               (cvode: exactly the defaults of CvodeSettings)
//   extreme     position error <= 0.05 mm along the flight  rtol 1e-11, atol groups   rtol 1e-11, atol groups
//
// "atol groups" = rtol × [100 m, 10 m/s, 1 rad/s, 1, 10 kg] for (position, velocity, body
// rates, attitude, propellant): each group's absolute tolerance is rtol times a size typical of
// that group in flight, so that near-zero components (the lateral velocity and rates) are
// controlled to the accuracy their effect on the trajectory needs, not to 1e-8 of an SI unit.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "balsim/integrators/settings.hpp"

namespace balsim {

/// The group sizes the presets scale by rtol: [100 m, 10 m/s, 1 rad/s, 1, 10 kg].
inline constexpr AbsTolGroups kToleranceGroupSizes{100.0, 10.0, 1.0, 1.0, 10.0};

struct AccuracyPreset {
  const char* name;
  const char* claim;  ///< what it keeps on the shipped vehicles (docs/integrators.md)
  double max_error_m;  ///< the claim's bound [m]
  bool impact_only;    ///< the bound is on the impact point (else on the position at every sample)
  double cvode_rtol;
  AbsTolGroups cvode_atol;
  double erk_rtol;
  AbsTolGroups erk_atol;
  /// The ERK table the preset selects ("": ErkSettings' default, Dormand–Prince 5(4)). An
  /// explicit table (`--erk-table`, ErkSettings::table set after apply_accuracy) wins.
  const char* erk_table = "";
};

std::span<const AccuracyPreset> accuracy_presets();
/// The preset named `name` (nullptr if none).
const AccuracyPreset* accuracy_preset(std::string_view name);
/// "dispersion | reference | extreme".
std::string accuracy_names();
/// Sets rtol and the atol groups of both adaptive integrators from the preset, and ERK's table
/// when the preset names one (dispersion: Cash–Karp 5(4), docs/integrators.md).
void apply_accuracy(const AccuracyPreset& a, CvodeSettings& cvode, ErkSettings& erk);

}  // namespace balsim
