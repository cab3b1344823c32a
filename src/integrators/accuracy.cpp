// balsim — the accuracy presets (include/balsim/integrators/accuracy.hpp).
#include "balsim/integrators/accuracy.hpp"

namespace balsim {

namespace {
constexpr AccuracyPreset kPresets[] = {
    // Cash–Karp: the cheapest table at this level on every shipped vehicle (docs/integrators.md,
    // "The table at the 1-m level").
    {"dispersion", "impact-point error <= 1 m", 1.0, true, 1e-6, kToleranceGroupSizes.scaled(1e-6), 1e-5,
     kToleranceGroupSizes.scaled(1e-5), "cash-karp-6-4-5"},
    {"reference", "position error <= 1 mm at every output time", 1e-3, false, 1e-10, AbsTolGroups::uniform(1e-8),
     1e-9, kToleranceGroupSizes.scaled(1e-9)},
    {"extreme", "position error <= 0.05 mm at every output time", 5e-5, false, 1e-11,
     kToleranceGroupSizes.scaled(1e-11), 1e-11, kToleranceGroupSizes.scaled(1e-11)},
};
}  // namespace

std::span<const AccuracyPreset> accuracy_presets() { return kPresets; }

const AccuracyPreset* accuracy_preset(std::string_view name) {
  for (const auto& p : kPresets)
    if (name == p.name) return &p;
  return nullptr;
}

std::string accuracy_names() {
  std::string s;
  for (const auto& p : kPresets) s += (s.empty() ? "" : " | ") + std::string(p.name);
  return s;
}

void apply_accuracy(const AccuracyPreset& a, CvodeSettings& cvode, ErkSettings& erk) {
  cvode.rtol = a.cvode_rtol;
  cvode.atol = a.cvode_atol.position_m;
  cvode.atol_groups = a.cvode_atol;
  erk.rtol = a.erk_rtol;
  erk.atol = a.erk_atol.position_m;
  erk.atol_groups = a.erk_atol;
  if (*a.erk_table != '\0') erk.table = a.erk_table;
}

}  // namespace balsim
