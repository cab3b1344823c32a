// balsim — multi-case runs (see include/balsim/sim/cases.hpp).
#include "balsim/sim/cases.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "balsim/error.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/io/vehicle_yaml.hpp"

namespace balsim {

double inpus_elevation_deg(int shot, double previous_deg) {
  // SUBROUTINE INPUS (listing A1.5): IF(NSHOT.EQ.1) THETO=45.0 … IF(NSHOT.EQ.6) THETO=70.0.
  if (shot >= 1 && shot <= 6) return 45.0 + 5.0 * (shot - 1);
  return previous_deg;
}

CaseSet deck_cases(const Deck& deck) {
  CaseSet set;
  set.deck_ncout = deck.ncout;
  if (deck.nfin <= 1) {
    Vehicle v = deck_to_vehicle(deck);
    set.cases.push_back({v.name, "the deck as punched (NFIN = 1)", std::move(v), deck_source_map(deck)});
    return set;
  }
  set.named = true;
  const int width = static_cast<int>(std::to_string(deck.nfin).size());
  double theto = deck.theto;
  for (int k = 1; k <= deck.nfin; ++k) {
    Deck d = deck;
    theto = inpus_elevation_deg(k, theto);
    d.theto = theto;
    RunCase c;
    c.name = fmt::format("case{:0{}d}", k, width);
    c.origin = fmt::format("INPUS shot {}: THETO = {:g} deg", k, theto);
    c.vehicle = deck_to_vehicle(d);
    c.where = deck_source_map(d);
    set.cases.push_back(std::move(c));
  }
  return set;
}

CaseSet yaml_cases(const std::string& text, const std::string& source_name, const std::string& base_dir) {
  VehicleFile f;
  std::vector<VehicleFile> cases = parse_vehicle_cases(text, source_name, base_dir, f);  // one parse
  CaseSet set;
  if (f.cases.empty()) {
    const std::string name = f.vehicle.name;
    set.cases.push_back({name, "the base file (no cases)", std::move(f.vehicle), std::move(f.where)});
    return set;
  }
  set.named = true;
  for (std::size_t i = 0; i < f.cases.size(); ++i)
    set.cases.push_back({f.cases[i].name,
                         "cases[" + std::to_string(i) + "], line " + std::to_string(f.cases[i].line),
                         std::move(cases[i].vehicle), std::move(cases[i].where)});
  return set;
}

CaseSet load_cases(const std::string& path) {
  if (is_deck_path(path)) return deck_cases(read_deck(path));
  return yaml_cases(read_input_file(path, "a vehicle file"), path,
                    std::filesystem::path(path).parent_path().string());
}

int ncout_tables(int ncout) {
  if (ncout < 0) return 0;  // OUTPU: NTABL = NCOUT − 10·(NCOUT/10) < 1 → no tables
  return std::min(ncout % 10, kOutputTables);
}

UnitSystem ncout_units(int ncout) { return ncout >= 10 ? UnitSystem::Metric : UnitSystem::Imperial; }

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string cases_csv(const std::vector<CaseOutcome>& rows) {
  std::string s =
      "case,status,range [m],apogee [m],flight_time [s],apogee_time [s],max_mach [-],max_qbar [Pa],"
      "cross_range [m],ground_range [m]\n";
  for (const auto& r : rows) {
    const FlightSummary& m = r.summary;
    s += fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", csv_field(r.name),
                     m.status, m.range_m, m.apogee_m, m.flight_time_s, m.apogee_time_s, m.max_mach, m.max_qbar_pa,
                     m.cross_range_m, m.ground_range_m());
  }
  return s;
}

std::string outab_text(const std::vector<CaseOutcome>& rows, UnitSystem u) {
  std::size_t w = 4;
  for (const auto& r : rows) w = std::max(w, r.name.size());
  const int nw = static_cast<int>(w);
  std::string s = fmt::format("SUMMARY TABLE (OUTAB), {} units; range = x_I downrange of the launch point, "
                              "cross range = y_I, ground range = their hypotenuse; apogee above sea level\n",
                              unit_system_name(u));
  const std::string len = unit_label(Dimension::Length, u);
  s += fmt::format("{:<{}} {:>12} {:>12} {:>12} {:>10} {:>9} {:>13} {:>10} {:>12}  {}\n", "CASE", nw, "RANGE",
                   "APOGEE", "FLIGHT-TIME", "T-APOGEE", "MAX.MACH", "MAX.DYN.PRES", "CROSS-R", "GROUND-R", "STATUS");
  s += fmt::format("{:<{}} {:>12} {:>12} {:>12} {:>10} {:>9} {:>13} {:>10} {:>12}\n", "", nw, len, len, "(SEC)",
                   "(SEC)", "(-)", unit_label(Dimension::Pressure, u), len, len);
  for (const auto& r : rows) {
    const FlightSummary& m = r.summary;
    s += fmt::format("{:<{}} {:>12.1f} {:>12.1f} {:>12.3f} {:>10.3f} {:>9.4f} {:>13.1f} {:>10.1f} {:>12.1f}  {}\n",
                     r.name, nw, to_units(m.range_m, Dimension::Length, u), to_units(m.apogee_m, Dimension::Length, u),
                     m.flight_time_s, m.apogee_time_s, m.max_mach, to_units(m.max_qbar_pa, Dimension::Pressure, u),
                     to_units(m.cross_range_m, Dimension::Length, u), to_units(m.ground_range_m(), Dimension::Length, u),
                     m.status);
  }
  return s;
}

}  // namespace balsim
