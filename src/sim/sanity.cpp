// balsim — sanity warnings on a vehicle (see include/balsim/sim/sanity.hpp).
#include "balsim/sim/sanity.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/physics/mass_properties.hpp"

namespace balsim {

namespace {

/// |ΔT| or |Δp| above this [%] is warned about (see sanity_warnings()).
constexpr double kDeviationWarnPct = 50.0;

/// x_cg in F_R [m] with `propellant` per stage.
double cg_x(const MassModel& mm, const std::vector<double>& propellant) {
  const std::vector<double> flow(propellant.size(), 0.0);
  MassProperties p;
  mm.evaluate(propellant, flow, p);
  return p.cg_R.x();
}

/// "M = 0.5, 0.8 and 1.2" for a list of Mach numbers.
std::string mach_list(const std::vector<double>& m) {
  std::string s = "M = ";
  for (std::size_t i = 0; i < m.size(); ++i)
    s += (i == 0 ? "" : i + 1 == m.size() ? " and " : ", ") + message_number(m[i], 4);
  return s;
}

}  // namespace

std::vector<std::string> sanity_warnings(const Vehicle& v) {
  std::vector<std::string> w;
  const AeroSpec& a = v.aero;
  const struct { const char* key; double value; const char* rate; } damping[] = {
      {"aerodynamics.clp", a.clp, "roll rate p"}, {"aerodynamics.cmq", a.cmq, "pitch rate q"},
      {"aerodynamics.cnr", a.cnr, "yaw rate r"}};
  for (const auto& d : damping)
    if (d.value > 0.0)
      w.push_back(fmt::format("{}: {} is positive: damping coefficients are negative, a positive one feeds the {} "
                              "instead of damping it (a sign typo? the flight may diverge)",
                              d.key, message_number(d.value), d.rate));
  // Atmosphere deviations far beyond Earth's air (A1.2 items 76–79 give no bound; the
  // validator only keeps T and p positive). Sea-level records span about 184–330 K
  // (−36 % to +15 % of 288.15 K) and 870–1084 hPa (−14 % to +7 %); ±50 % is well past both.
  const AtmosphereSpec& at = v.atmosphere;
  for (std::size_t i = 0; i < at.dev_alt_m.size(); ++i) {
    const double dT = i < at.dev_temperature_pct.size() ? at.dev_temperature_pct[i] : 0.0;
    const double dp = i < at.dev_pressure_pct.size() ? at.dev_pressure_pct[i] : 0.0;
    if (std::abs(dT) <= kDeviationWarnPct && std::abs(dp) <= kDeviationWarnPct) continue;
    w.push_back(fmt::format("environment.atmosphere_deviations: row {} (altitude {} m) deviates by {} % in "
                            "temperature and {} % in pressure, beyond ±{} % (Earth's sea-level records are within "
                            "−36/+15 % and −14/+7 %); density scales by (1 + dp)/(1 + dT), a flight in such air "
                            "may be stiff or meaningless (percent, not a fraction?)",
                            i + 1, message_number(at.dev_alt_m[i]), message_number(dT), message_number(dp),
                            message_number(kDeviationWarnPct)));
    break;  // one warning names the first such row
  }
  if (a.ref_diameter_m <= 0.0 || a.mach.empty()) return w;
  const MassModel mm(v);
  const std::vector<double> loaded = mm.loaded_propellant_kg();
  std::vector<double> burnt(loaded.size(), 0.0);
  for (std::size_t i = 0; i < loaded.size() && i < v.stages.size(); ++i)
    if (v.stages[i].failed) burnt[i] = loaded[i];  // a stage that never ignites keeps its propellant
  const struct { const char* when; double xcg; } states[] = {{"loaded (launch)", cg_x(mm, loaded)},
                                                             {"burnt out", cg_x(mm, burnt)}};
  for (const auto& s : states) {
    std::vector<double> bad;
    double worst = 0.0;
    for (std::size_t i = 0; i < a.mach.size() && i < a.xcp_m.size(); ++i) {
      const double sm = static_margin_calibres(a.xcp_m[i] + a.dxcp_m, s.xcg, a.ref_diameter_m);
      if (sm < 0.0) {
        bad.push_back(a.mach[i]);
        worst = std::min(worst, sm);
      }
    }
    if (!bad.empty())
      w.push_back(fmt::format("aerodynamics.mach_table: the centre of pressure is ahead of the centre of gravity "
                              "(x_cg = {} m, {}) at {}: static margin down to {} calibres (statically unstable; "
                              "xcp_m is measured rearward from the nose)",
                              message_number(s.xcg, 6), s.when, mach_list(bad), message_number(worst, 3)));
  }
  return w;
}

}  // namespace balsim
