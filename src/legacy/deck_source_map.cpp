// balsim — the card and columns of every Vehicle key of a converted deck (deck_source_map in
// balsim/legacy/deck.hpp): the keys validate() and the run limits name (docs/vehicle-format.md)
// mapped to the A1.2 variables deck_to_vehicle() (deck_convert.cpp) converts them from.
#include <string>
#include <utility>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/legacy/deck.hpp"

namespace balsim {
namespace {

std::string idx(const std::string& name, std::size_t i) { return name + "(" + std::to_string(i + 1) + ")"; }

class DeckKeys {
 public:
  explicit DeckKeys(const Deck& d) : d_(d), map_(d.source) {}
  /// Records `canonical` at the field of deck variable `var` (if the deck read it).
  void put(const std::string& canonical, const std::string& var) {
    const auto it = d_.where.find(var);
    if (it == d_.where.end()) return;
    const DeckLocation& l = it->second;
    const int last = l.column + (l.width > 0 ? l.width : 1) - 1;
    map_.record(canonical, l.card, l.column, var,
                "card " + std::to_string(l.card) + ", columns " + std::to_string(l.column) + "-" +
                    std::to_string(last) + ", deck converted to SI: ");
  }
  /// `base`.x_m, .r_m, .phi_deg from variables x, r, phi.
  void point(const std::string& base, const std::string& x, const std::string& r, const std::string& phi) {
    put(base, x);
    put(base + ".x_m", x);
    put(base + ".r_m", r);
    put(base + ".phi_deg", phi);
  }
  SourceMap take() { return std::move(map_); }

 private:
  const Deck& d_;
  SourceMap map_;
};

}  // namespace

SourceMap deck_source_map(const Deck& d) {
  DeckKeys k(d);
  const std::vector<std::pair<const char*, const char*>> scalars{
      {"simulation.formulation", "NOROL"},      {"simulation.dt_coast_s", "DEL1"},
      {"simulation.dt_burn_s", "DEL2"},         {"simulation.t_stop_s", "TSTOP"},
      {"simulation.alt_stop_m", "ALTST"},       {"simulation.sample_dt_s", "DELPT"},
      {"launch", "THETO"},                      {"launch.rail_length_m", "SGUID"},
      {"launch.x_m", "XIO"},                    {"launch.y_m", "YIO"},
      {"launch.altitude_m", "ALTO"},            {"launch.u_mps", "UO"},
      {"launch.v_mps", "VO"},                   {"launch.w_mps", "WO"},
      {"launch.elevation_deg", "THETO"},        {"launch.azimuth_deg", "PSIO"},
      {"launch.roll_deg", "PHIO"},              {"launch.p_dps", "PO"},
      {"launch.q_dps", "QO"},                   {"launch.r_dps", "RO"},
      {"aerodynamics.clp", "CLP"},              {"aerodynamics.cmq", "CMQ"},
      {"aerodynamics.cnr", "CMQ"},              {"aerodynamics.cl_delta", "CLDA"},
      {"aerodynamics.fin_cant_deg", "DELTF"},   {"aerodynamics.reference_diameter_m", "B"},
      {"aerodynamics.reference_area_m2", "SREF"}, {"aerodynamics.pseudo_fin.cl_alpha", "CLFIN"},
      {"aerodynamics.pseudo_fin.cant_deg", "DDFIN"}, {"aerodynamics.pseudo_fin.x_m", "CPFIN"},
      {"aerodynamics.pseudo_fin.phi_deg", "PHFIN"}, {"aerodynamics.pseudo_fin.efficiency", "FIFAC"},
      {"aerodynamics.dxcp_m", "DXCP"},          {"aerodynamics.fxcn", "FXCN"},
      {"aerodynamics.fxcd", "FXCD"},            {"aerodynamics.mach_table", "NMACH"},
      {"airframe.mass_kg", "WTAPE"},            {"airframe.ixx_kgm2", "XIXTP"},
      {"airframe.iyy_kgm2", "XIYTP"},           {"airframe.izz_kgm2", "DIYZ"},
      {"payload.mass_kg", "WPLD"},              {"motors", "MTYPE"},
      {"stages", "NKICK"},                      {"environment.wind", "NALTW"},
      {"environment.atmosphere_deviations", "NALTA"}};
  for (const auto& [canonical, var] : scalars) k.put(canonical, var);
  k.point("airframe.cg", "XCGTP", "RCGTP", "PCGTP");
  k.point("payload.cg", "XCGPL", "RCGPL", "PCGPL");
  for (std::size_t i = 0; i < d.mach.size(); ++i)
    k.put(indexed_key("aerodynamics.mach_table.rows", i), idx("AMACH", i));
  for (std::size_t i = 0; i < d.motors.size(); ++i) {
    const std::string m = indexed_key("motors", i);
    k.put(m, idx("WTE", i));
    k.put(m + ".case_mass_kg", idx("WTE", i));
    k.put(m + ".propellant_mass_kg", idx("WTPR", i));
    k.put(m + ".isp_s", idx("SPIMP", i));
    k.put(m + ".thrust_factor", idx("CTHR", i));
    k.put(m + ".time_factor", idx("CTHRT", i));
    k.put(m + ".thrust", idx("NTTHR", i));
    for (std::size_t j = 0; j < d.motors[i].tthrt.size(); ++j)
      k.put(indexed_key(m + ".thrust", j),
            "TTHRT(" + std::to_string(j + 1) + "," + std::to_string(i + 1) + ")");
  }
  for (std::size_t i = 0; i < d.stages.size(); ++i) {
    const std::string s = indexed_key("stages", i);
    k.put(s, idx("NTYPE", i));
    k.put(s + ".motor", idx("NTYPE", i));
    k.put(s + ".count", idx("NMOT", i));
    k.put(s + ".ignition_time_s", idx("TIG", i));
    k.point(s + ".thrust_point", idx("XTHR", i), idx("RTHR", i), idx("PTHR", i));
    k.put(s + ".theta_deg", idx("DTHR", i));
    k.put(s + ".delta_deg", idx("ATHR", i));
    k.point(s + ".case_cg", idx("XEMPT", i), idx("REMPT", i), idx("PEMPT", i));
    k.point(s + ".propellant_cg", idx("XPROP", i), idx("RPROP", i), idx("PPROP", i));
    k.put(s + ".nozzle_torque_m", idx("TORQL", i));
    k.put(s + ".plume_drag", idx("TCCD", i));
    k.put(s + ".plume_normal", idx("TCCL", i));
    k.put(s + ".plume_cp", idx("TCCP", i));
  }
  for (std::size_t i = 0; i < d.wind.size(); ++i) k.put(indexed_key("environment.wind", i), idx("ALTW", i));
  for (std::size_t i = 0; i < d.atmos.size(); ++i)
    k.put(indexed_key("environment.atmosphere_deviations", i), idx("ALTA", i));
  return k.take();
}

}  // namespace balsim
