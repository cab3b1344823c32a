// nesc_check — NASA/TM-2015-218675 atmospheric check cases 1, 2, 4, 6 against balsim.
//
//   nesc_check --case N --data DIR --out DIR [--earth wgs84] [--quiet]
//
// Loads DIR/caseNN.yaml, flies it with CVODE (rtol = atol = 1e-12), reads every reference
// tool's CSV (DIR/Atmos_NN_*/Atmos_NN_sim_XX.csv) and compares, at every reference sample
// time (0.1 s grid), every comparable column: our value against the median of the tools,
// next to the spread (max − min) between the tools. Writes OUT/nesc_caseNN.md (table),
// OUT/nesc_caseNN.json (table + every time history, for the plots). Exit status 0 when
// every column is within its tolerance, 1 when one is not, 2 on an error.
//
// Tolerance per column (README.md in validation/nesc explains the choice):
//   tol = max( spread,  digits,  8 eps max(|median|, 1) )
//   spread  the largest inter-tool spread over the run, tools flagged as outliers by the
//           data set's README excluded (SIM 02 in cases 2 and 4) — we may not differ from
//           the consensus by more than the independent tools differ among themselves;
//   digits  half a unit in the last digit a tool prints (at the value's magnitude), the
//           coarsest over the tools: the resolution below which the references say nothing;
//   8 eps   eight double rounding errors of the value (exact-zero columns).
//
// Rotating-Earth cases (1, 2, 6): the references' Euler angles are relative to the local
// NED frame, which at the equator turns about North by χ(t) = ω_E t + (λ(t) − λ(0)) relative
// to inertial space (λ: the tool's own longitude). We compare against L_BI = L_B,NED R_x(χ),
// i.e. attitude relative to the inertial frame that coincided with NED at t = 0, which is
// what balsim's flat non-rotating F_I is. The east drift (feVelocity_Y, ≈ 2 ft/s at 30 s)
// is a Coriolis effect with no counterpart on a non-rotating Earth: not compared.
//
// --earth wgs84 (cases 1, 2, 6): flies DIR/caseNN_wgs84.yaml on balsim's rotating WGS-84 Earth
// (docs/earth.md) and compares the references' own columns directly — Euler angles relative to
// the local NED frame, body rates relative to inertial space (ω_B + L_BI Ω_I), the NED ground
// velocity including the east drift, latitude and longitude — with no NED correction. Writes
// OUT/nesc_caseNN_wgs84.{md,json}.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/physics/frames.hpp"
#include "balsim/physics/gravity.hpp"
#include "balsim/sim/simulation.hpp"
#include "check_report.hpp"

namespace fs = std::filesystem;
using namespace balsim;

namespace {

constexpr double kFt = 0.3048;                                   // m per ft (exact)
constexpr double kSlug = 0.45359237 * 9.80665 / 0.3048;          // kg per slug (exact)
constexpr double kSlugPerFt3 = kSlug / (kFt * kFt * kFt);        // kg/m³ per slug/ft³
constexpr double kDeg = 180.0 / std::numbers::pi;
// WGS-84 constants the reference tools used (README.md, "Gravity": reproduced from their
// own t = 0 rows: localGravity to 4e-11 ft/s², eiVelocity_Y / r to 1e-12 relative).
constexpr double kGM = 3.986004418e14;      // m³/s²
constexpr double kA = 6378137.0;            // m, equatorial radius
constexpr double kJ2 = 1.08262982e-3;
constexpr double kOmegaE = 7.292115e-5;     // rad/s
constexpr double kRround = 6371007.1809;    // m, case 4's round Earth (20902254.5305 ft)
constexpr double kH0 = 30000.0 * kFt;       // 9144 m

struct CaseDef {
  int id;
  std::string dir;               // reference folder
  bool rotating;                 // references on a rotating Earth → NED correction
  std::vector<std::string> outliers;  // tools the data set's README names as outliers
  std::string gravity_note;
};

const std::vector<CaseDef>& cases() {
  static const std::vector<CaseDef> c = {
      {1, "Atmos_01_DroppedSphere", true, {}, "equatorial effective gravity (fit)"},
      {2, "Atmos_02_TumblingBrickNoDamping", true, {"02"}, "equatorial effective gravity (fit)"},
      {4, "Atmos_04_DroppedSphereRoundNonRotation", false, {"02"}, "inverse square, exact"},
      {6, "Atmos_06_DroppedSphereEllipsoidalNoWind", true, {}, "equatorial effective gravity (fit)"},
  };
  return c;
}

/// The vertical acceleration the references' Earth model produces (README.md, "Gravity").
double g_reference(int case_id, double h) {
  if (case_id == 4) return kGM / ((kRround + h) * (kRround + h));
  const double r = kA + h, r0 = kA + kH0;
  return kGM / (r * r) * (1.0 + 1.5 * kJ2 * (kA / r) * (kA / r)) -
         kOmegaE * kOmegaE * std::pow(r0, 4) / (r * r * r);
}

struct ColDef {
  std::string ref;    // reference CSV column
  std::string ours;   // trajectory_columns() name
  std::string unit;   // reference unit
  double scale;       // ours (balsim units) × scale → reference unit
  bool angle;         // compare modulo 360°
};

/// The columns compared on the WGS-84 Earth besides columns(): the Coriolis drift and the position.
const std::vector<ColDef>& wgs84_columns() {
  static const std::vector<ColDef> c = {
      {"feVelocity_ft_s_X", "", "ft/s", 1.0 / kFt, false},
      {"feVelocity_ft_s_Y", "", "ft/s", 1.0 / kFt, false},
      {"latitude_deg", "", "deg", 1.0, false},
      {"longitude_deg", "", "deg", 1.0, false},
  };
  return c;
}

const std::vector<ColDef>& columns() {
  static const std::vector<ColDef> c = {
      {"altitudeMsl_ft", "altitude", "ft", 1.0 / kFt, false},
      {"feVelocity_ft_s_Z", "vz", "ft/s", 1.0 / kFt, false},
      {"mach", "mach", "-", 1.0, false},
      {"airDensity_slug_ft3", "density", "slug/ft^3", 1.0 / kSlugPerFt3, false},
      {"bodyAngularRateWrtEi_deg_s_Roll", "p", "deg/s", 1.0, false},
      {"bodyAngularRateWrtEi_deg_s_Pitch", "q", "deg/s", 1.0, false},
      {"bodyAngularRateWrtEi_deg_s_Yaw", "r", "deg/s", 1.0, false},
      {"eulerAngle_deg_Roll", "phi", "deg", 1.0, true},
      {"eulerAngle_deg_Pitch", "theta", "deg", 1.0, true},
      {"eulerAngle_deg_Yaw", "psi", "deg", 1.0, true},
  };
  return c;
}

double wrap180(double a) {
  a = std::fmod(a + 180.0, 360.0);
  if (a < 0) a += 360.0;
  return a - 180.0;
}

/// Significant digits printed in a CSV number ("15598.90389" → 10, "30000.0" → 6, "0.0" → 0).
int sig_digits(const std::string& s) {
  std::string m = s.substr(0, s.find_first_of("eE"));
  std::string d;
  for (char ch : m)
    if (ch >= '0' && ch <= '9') d += ch;
  const auto first = d.find_first_not_of('0');
  return first == std::string::npos ? 0 : static_cast<int>(d.size() - first);
}

/// Printing resolution of one tool's column: half a unit in the S-th significant digit of the
/// value, S = the most significant digits the tool printed anywhere in that column (a tool
/// prints "30000.0" for the exact start altitude and "29999.8400245" after it: the resolution
/// is that of the 12 digits). A column the tool printed identically in every row (a constant,
/// "10.0" deg/s) is exact. An exact zero has no rounding.
double digits_floor(double v, int S) {
  if (v == 0.0 || S <= 0) return 0.0;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - S + 1);
}

struct RefTable {
  std::string tool;                         // "01".."06"
  std::map<long, std::vector<std::string>> rows;  // k (t = 0.1 k) → raw fields
  std::map<std::string, std::size_t> col;   // name → index
  bool has(const std::string& c) const { return col.count(c) != 0; }
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream ss(line);
  while (std::getline(ss, cur, ',')) {
    while (!cur.empty() && (cur.back() == '\r' || cur.back() == ' ')) cur.pop_back();
    out.push_back(cur);
  }
  return out;
}

RefTable read_ref(const fs::path& p) {
  RefTable t;
  const std::string stem = p.stem().string();
  t.tool = stem.substr(stem.size() - 2);
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::string line;
  std::getline(in, line);
  const auto hdr = split_csv(line);
  for (std::size_t i = 0; i < hdr.size(); ++i) t.col[hdr[i]] = i;
  if (!t.has("time")) throw std::runtime_error(p.string() + ": no time column");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto f = split_csv(line);
    const double time = std::stod(f[t.col["time"]]);
    const long k = std::lround(time * 10.0);
    // Only rows on the 0.1-s grid (SIM 05 wrote float32 times such as 29.899999618).
    if (std::abs(time - 0.1 * static_cast<double>(k)) > 1e-4) continue;
    t.rows[k] = std::move(f);
  }
  return t;
}

struct Series {
  std::vector<double> value;   // per sample k (NaN if missing)
  std::vector<double> floor;   // printed-digit floor per sample
};

/// One tool's values of a column on the grid k = 0..K; Euler angles corrected for the Earth's
/// rotation when `rotating`. Empty when the tool lacks the column.
std::optional<Series> tool_series(const RefTable& t, const ColDef& c, long K, bool rotating) {
  if (!t.has(c.ref)) return std::nullopt;
  Series s;
  s.value.assign(K + 1, std::numeric_limits<double>::quiet_NaN());
  s.floor.assign(K + 1, 0.0);
  const bool euler = c.ref.rfind("eulerAngle", 0) == 0;
  if (euler && !(t.has("eulerAngle_deg_Roll") && t.has("eulerAngle_deg_Pitch") && t.has("eulerAngle_deg_Yaw")))
    return std::nullopt;
  // Per column: the most significant digits printed, or 0 (exact) for a constant column.
  auto resolution = [&](const std::string& name) {
    const std::size_t i = t.col.at(name);
    int S = 0;
    bool constant = true;
    const std::string& first = t.rows.begin()->second[i];
    for (const auto& [k, f] : t.rows) {
      S = std::max(S, sig_digits(f[i]));
      constant = constant && f[i] == first;
    }
    return constant ? 0 : S;
  };
  const int S_main = resolution(c.ref);
  const int S_roll = euler ? resolution("eulerAngle_deg_Roll") : 0;
  const int S_pitch = euler ? resolution("eulerAngle_deg_Pitch") : 0;
  const int S_yaw = euler ? resolution("eulerAngle_deg_Yaw") : 0;
  const bool have_lon = t.has("longitude_deg");
  double lon0 = 0.0;
  if (have_lon && t.rows.count(0)) lon0 = std::stod(t.rows.at(0)[t.col.at("longitude_deg")]);
  for (const auto& [k, f] : t.rows) {
    if (k < 0 || k > K) continue;
    const std::string& raw = f[t.col.at(c.ref)];
    if (!euler) {
      s.value[k] = std::stod(raw);
      s.floor[k] = digits_floor(s.value[k], S_main);
      continue;
    }
    const std::string& rr = f[t.col.at("eulerAngle_deg_Roll")];
    const std::string& rp = f[t.col.at("eulerAngle_deg_Pitch")];
    const std::string& ry = f[t.col.at("eulerAngle_deg_Yaw")];
    EulerAngles e{std::stod(rr) / kDeg, std::stod(rp) / kDeg, std::stod(ry) / kDeg};
    // The corrected angles mix all three printed angles (a rotation: no amplification away
    // from θ = ±90°): the coarsest of the three printed resolutions.
    s.floor[k] = std::max({digits_floor(e.phi * kDeg, S_roll), digits_floor(e.theta * kDeg, S_pitch),
                           digits_floor(e.psi * kDeg, S_yaw)});
    if (rotating) {
      // NED(t) = NED(0) turned by χ about North (the spin axis at the equator).
      const double lon = have_lon ? std::stod(f[t.col.at("longitude_deg")]) : 0.0;
      const double chi = kOmegaE * 0.1 * static_cast<double>(k) + (lon - lon0) / kDeg;
      Mat3 Rx;
      Rx << 1, 0, 0, 0, std::cos(chi), std::sin(chi), 0, -std::sin(chi), std::cos(chi);
      e = euler_from_dcm(dcm_BI(e) * Rx);
    }
    const double v = c.ref == "eulerAngle_deg_Roll" ? e.phi : c.ref == "eulerAngle_deg_Pitch" ? e.theta : e.psi;
    s.value[k] = v * kDeg;
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct ColResult {
  ColDef def;
  std::vector<std::string> used, excluded, missing;
  std::vector<double> ours, med, spread, spread_all, dfloor;  // per k
  std::map<std::string, std::vector<double>> tools;           // per tool, per k
  std::string nearest;      // the used tool closest to balsim over the whole run
  double nearest_diff = 0;  // max over t of |balsim − that tool|
  double max_diff = 0, t_max_diff = 0, max_spread = 0, max_spread_all = 0, max_floor = 0, tol = 0;
  bool pass = false;
};

std::string fmt(double v, int prec = 4) { return v == 0.0 ? "0" : balsim::validation::sig(v, prec); }
std::string fixed(double v, int prec) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "–" : s;
}

/// Our value of a reference column at each sample on the WGS-84 Earth, from the flight point
/// re-evaluated at the row's state: everything in the references' own frames and units.
std::map<std::string, std::vector<double>> wgs84_series(const SixDof& sys, const FlightResult& res,
                                                        const std::vector<long>& row_of_k) {
  std::map<std::string, std::vector<double>> out;
  const Earth& e = sys.earth();
  for (long k = 0; k < static_cast<long>(row_of_k.size()); ++k) {
    const std::size_t i = static_cast<std::size_t>(row_of_k[k]);
    FlightPoint fp;
    Branch b;
    b.mode = res.row_mode[i];
    sys.evaluate(res.rows[i][0], res.row_state[i], b, fp);
    const Mat3& L_IN = fp.earth.L_IN;
    const Vec3 v_N = L_IN.transpose() * fp.v_I;                    // NED ground velocity
    const EulerAngles eN = euler_from_dcm(fp.L_BI * L_IN);          // L_BN = L_BI L_IN
    const Vec3 w_in = fp.w_B + fp.L_BI * e.omega_I();                // rate relative to inertial space
    auto put = [&](const std::string& c, double v) {
      auto& s = out[c];
      s.resize(row_of_k.size());
      s[k] = v;
    };
    put("altitudeMsl_ft", fp.altitude_m / kFt);
    put("feVelocity_ft_s_X", v_N.x() / kFt);
    put("feVelocity_ft_s_Y", v_N.y() / kFt);
    put("feVelocity_ft_s_Z", v_N.z() / kFt);
    put("mach", fp.aero.mach);
    put("airDensity_slug_ft3", fp.atm.density_kgpm3 / kSlugPerFt3);
    put("bodyAngularRateWrtEi_deg_s_Roll", w_in.x() * kDeg);
    put("bodyAngularRateWrtEi_deg_s_Pitch", w_in.y() * kDeg);
    put("bodyAngularRateWrtEi_deg_s_Yaw", w_in.z() * kDeg);
    put("eulerAngle_deg_Roll", eN.phi * kDeg);
    put("eulerAngle_deg_Pitch", eN.theta * kDeg);
    put("eulerAngle_deg_Yaw", eN.psi * kDeg);
    put("latitude_deg", fp.earth.latitude_rad * kDeg);
    put("longitude_deg", fp.earth.longitude_rad * kDeg);
    // Integration floors (see kIntegrationFloor): a component of a vector the integrator carries
    // in another frame (v in the tumbling F_B, r in F_I) holds rtol·|vector| of it.
    put("|v| ft/s", fp.v_I.norm() / kFt);
    put("|r| deg", fp.r_I.norm() / kA * kDeg);
  }
  return out;
}

/// The comparison's integration floor on the WGS-84 Earth: 10 × rtol (1e-12) of the vector a
/// column is a component of. The NED velocity and the latitude are components of vectors carried
/// in frames the references do not use (the ground velocity in the tumbling body frame, the
/// position in the Earth-fixed F_I): a component that is exactly 0 for the tools then carries
/// the integrator's relative error of the whole vector, and 10 × the local tolerance bounds its
/// global growth over the 30 s (case 2: 5e-12 |v| observed). Without it, the tools' exact
/// agreement (1e-13 ft/s) would ask more than double-precision integration of a 960-ft/s vector
/// in a rotating frame can give.
constexpr double kIntegrationFloor = 10.0 * 1e-12;

int run(int case_id, const fs::path& data, const fs::path& out, bool quiet, bool wgs84) {
  const auto it = std::find_if(cases().begin(), cases().end(), [&](const CaseDef& c) { return c.id == case_id; });
  if (it == cases().end()) throw std::runtime_error("unknown case " + std::to_string(case_id) + " (1, 2, 4, 6)");
  CaseDef cd = *it;
  if (wgs84 && !cd.rotating) throw std::runtime_error("--earth wgs84: case " + std::to_string(case_id) + " is not on the rotating Earth");
  char nn[8];
  std::snprintf(nn, sizeof nn, "%02d", case_id);
  const std::string tag = "case" + std::string(nn) + (wgs84 ? "_wgs84" : "");
  const fs::path yaml = data / (tag + ".yaml");
  if (wgs84) {
    cd.rotating = false;  // the references' local-NED angles are compared as they are
    cd.gravity_note = "WGS-84 point mass + J2 and centrifugal (the Earth model)";
  }

  // --- fly ---
  const Vehicle v = load_vehicle_yaml(yaml.string());
  const SixDof sys(v);
  RunOptions opt;
  opt.integrator = IntegratorKind::Cvode;
  opt.cvode.rtol = 1e-12;  // tight: the integration error must sit far below the tool spread
  opt.cvode.atol = 1e-12;
  const FlightResult res = simulate(sys, opt);
  if (res.summary.status == "solver_failure") throw std::runtime_error("solver failure: " + res.summary.message);
  const auto& tc = trajectory_columns();
  auto ci = [&](const std::string& n) {
    for (std::size_t i = 0; i < tc.size(); ++i)
      if (tc[i].name == n) return i;
    throw std::runtime_error("no trajectory column " + n);
  };
  const long K = std::lround(v.sim.t_stop_s * 10.0);
  std::vector<const std::vector<double>*> our_row(K + 1, nullptr);
  std::vector<long> row_of_k(K + 1, -1);
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const double t = res.rows[i][0];
    const long k = std::lround(t * 10.0);
    if (k >= 0 && k <= K && std::abs(t - 0.1 * static_cast<double>(k)) < 1e-9) {
      our_row[k] = &res.rows[i];
      row_of_k[k] = static_cast<long>(i);
    }
  }
  for (long k = 0; k <= K; ++k)
    if (!our_row[k]) throw std::runtime_error("no balsim row at t = " + std::to_string(0.1 * static_cast<double>(k)));
  std::map<std::string, std::vector<double>> derived;
  if (wgs84) derived = wgs84_series(sys, res, row_of_k);

  // --- gravity: the engine's law against the references' law over the altitudes flown ---
  const Gravity grav(v.gravity);
  double g_resid = 0.0;
  const std::size_t ialt = ci("altitude");
  double hmin = 1e300, hmax = -1e300;
  for (long k = 0; k <= K; ++k) {
    const double h = (*our_row[k])[ialt];
    hmin = std::min(hmin, h);
    hmax = std::max(hmax, h);
  }
  for (int i = 0; i <= 1000; ++i) {
    const double h = hmin + (hmax - hmin) * i / 1000.0;
    g_resid = std::max(g_resid, std::abs(grav.at(h) - g_reference(case_id, h)));
  }
  // 1e-7 m/s² moves the 30-s altitude by at most ½·1e-7·30² = 4.5e-5 m = 1.5e-4 ft, ten times
  // below the smallest inter-tool altitude spread (1.6e-3 ft, case 1).
  const double g_tol = 1e-7;
  const bool g_pass = wgs84 || g_resid <= g_tol;  // WGS-84: no fit, the field itself is flown

  // --- references ---
  std::vector<RefTable> refs;
  for (const auto& e : fs::directory_iterator(data / cd.dir))
    if (e.path().extension() == ".csv") refs.push_back(read_ref(e.path()));
  std::sort(refs.begin(), refs.end(), [](const RefTable& a, const RefTable& b) { return a.tool < b.tool; });
  if (refs.size() < 2) throw std::runtime_error("fewer than two reference tools in " + (data / cd.dir).string());

  std::vector<ColResult> results;
  std::vector<ColDef> cols = columns();
  if (wgs84) cols.insert(cols.end(), wgs84_columns().begin(), wgs84_columns().end());
  for (const ColDef& c : cols) {
    ColResult r;
    r.def = c;
    if (wgs84) {
      r.ours = derived.at(c.ref);
    } else {
      const std::size_t oi = ci(c.ours);
      r.ours.resize(K + 1);
      for (long k = 0; k <= K; ++k) r.ours[k] = (*our_row[k])[oi] * c.scale;
    }
    std::map<std::string, Series> ser;
    for (const auto& t : refs) {
      auto s = tool_series(t, c, K, cd.rotating);
      if (!s) { r.missing.push_back(t.tool); continue; }
      const bool out_tool = std::find(cd.outliers.begin(), cd.outliers.end(), t.tool) != cd.outliers.end();
      (out_tool ? r.excluded : r.used).push_back(t.tool);
      r.tools[t.tool] = s->value;
      ser[t.tool] = std::move(*s);
    }
    if (r.used.empty()) continue;
    r.med.assign(K + 1, 0.0);
    r.spread.assign(K + 1, 0.0);
    r.spread_all.assign(K + 1, 0.0);
    r.dfloor.assign(K + 1, 0.0);
    for (long k = 0; k <= K; ++k) {
      // Angles: unwrap every tool next to the first used tool's value before comparing.
      const double anchor = ser[r.used[0]].value[k];
      auto val = [&](const std::string& tool) {
        const double x = ser[tool].value[k];
        return c.angle && std::isfinite(anchor) ? anchor + wrap180(x - anchor) : x;
      };
      std::vector<double> u, a;
      double fl = 0.0;
      for (const auto& tool : r.used) {
        const double x = val(tool);
        if (!std::isfinite(x)) continue;
        u.push_back(x);
        fl = std::max(fl, ser[tool].floor[k]);
      }
      for (const auto& [tool, s] : ser) {
        const double x = val(tool);
        if (std::isfinite(x)) a.push_back(x);
      }
      if (u.empty()) throw std::runtime_error(c.ref + ": no reference value at t = " + std::to_string(0.1 * static_cast<double>(k)));
      r.med[k] = median(u);
      r.spread[k] = *std::max_element(u.begin(), u.end()) - *std::min_element(u.begin(), u.end());
      r.spread_all[k] = *std::max_element(a.begin(), a.end()) - *std::min_element(a.begin(), a.end());
      r.dfloor[k] = fl;
      const double d = c.angle ? std::abs(wrap180(r.ours[k] - r.med[k])) : std::abs(r.ours[k] - r.med[k]);
      if (k == 0 || d > r.max_diff) {
        r.max_diff = d;
        r.t_max_diff = 0.1 * static_cast<double>(k);
      }
      r.max_spread = std::max(r.max_spread, r.spread[k]);
      r.max_spread_all = std::max(r.max_spread_all, r.spread_all[k]);
      r.max_floor = std::max(r.max_floor, fl);
    }
    // The used tool nearest to us (max over t of the difference): informative only.
    r.nearest_diff = std::numeric_limits<double>::infinity();
    for (const auto& tool : r.used) {
      double m = 0.0;
      for (long k = 0; k <= K; ++k) {
        const double x = ser[tool].value[k];
        if (!std::isfinite(x)) continue;
        m = std::max(m, c.angle ? std::abs(wrap180(r.ours[k] - x)) : std::abs(r.ours[k] - x));
      }
      if (m < r.nearest_diff) { r.nearest_diff = m; r.nearest = tool; }
    }
    if (wgs84) {
      const char* vec = c.ref.rfind("feVelocity", 0) == 0 ? "|v| ft/s"
                        : (c.ref == "latitude_deg" || c.ref == "longitude_deg") ? "|r| deg" : nullptr;
      if (vec)
        for (double x : derived.at(vec)) r.max_floor = std::max(r.max_floor, kIntegrationFloor * x);
    }
    double mag = 1.0;
    for (double m : r.med) mag = std::max(mag, std::abs(m));
    // Tolerance: see the header comment and README.md ("Tolerances").
    r.tol = std::max({r.max_spread, r.max_floor, 8.0 * std::numeric_limits<double>::epsilon() * mag});
    r.pass = r.max_diff <= r.tol;
    results.push_back(std::move(r));
  }

  // --- report ---
  bool all = g_pass;
  for (const auto& r : results) all = all && r.pass;
  std::ostringstream md;
  md << "### NESC atmospheric case " << case_id << (wgs84 ? " on the WGS-84 Earth" : "") << " (`" << cd.dir << "`)\n\n";
  md << "Vehicle `" << yaml.filename().string() << "`; CVODE Adams, rtol = atol = 1e-12; "
     << res.integration.stats.steps << " steps. Reference tools: ";
  {
    std::vector<std::string> all_tools;
    for (const auto& t : refs) all_tools.push_back("SIM " + t.tool);
    md << join(all_tools);
  }
  md << (cd.outliers.empty() ? "; no outlier excluded" : "; excluded from median and spread: SIM " + join(cd.outliers) + " (outlier per the data set's README)")
     << ". Gravity: " << cd.gravity_note;
  if (wgs84)
    md << ". Every column in the references' own frame: Euler angles relative to the local NED frame, "
          "body rates relative to inertial space, NED ground velocity (the east drift feVelocity_Y), "
          "latitude and longitude. The digits floor of the NED velocity and of latitude and longitude "
          "includes the integration floor 10 × rtol × |v| (resp. |r|): components of vectors integrated in "
          "other frames (nesc_check.cpp, kIntegrationFloor).\n";
  else
    md << ", max |g_balsim − g_ref| over " << fixed(hmin, 0) << "–" << fixed(hmax, 0) << " m = " << fmt(g_resid, 2)
       << " m/s² (limit " << fmt(g_tol, 2) << ") " << (g_pass ? "ok" : "**FAIL**") << ".\n";
  if (cd.rotating)
    md << "Euler angles: references rotated from the local NED frame to the inertial frame (χ = ω_E t + Δλ "
          "about North). The east drift (feVelocity_Y) is a Coriolis effect: not compared.\n";
  md << "\n| column | unit | tools | balsim at 30 s | median at 30 s | max \\|balsim − median\\| (at t) | "
        "tool spread (non-outlier) | spread (all) | digits floor | tolerance | | nearest tool: max diff |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    md << "| `" << r.def.ref << "` | " << r.def.unit << " | " << join(r.used)
       << (r.excluded.empty() ? "" : " (excl. " + join(r.excluded) + ")") << " | " << fmt(r.ours[K], 10)
       << " | " << fmt(r.med[K], 10) << " | " << fmt(r.max_diff, 3) << " (" << fixed(r.t_max_diff, 1) << " s) | "
       << fmt(r.max_spread, 3) << " | " << fmt(r.max_spread_all, 3) << " | " << fmt(r.max_floor, 2) << " | "
       << fmt(r.tol, 3) << " | " << (r.pass ? "ok" : "**FAIL**") << " | SIM " << r.nearest << ": "
       << fmt(r.nearest_diff, 3) << " |\n";
  }
  md << "\n";

  nlohmann::json j;
  j["case"] = case_id;
  j["dir"] = cd.dir;
  j["pass"] = all;
  j["gravity"] = {{"max_residual_mps2", g_resid}, {"limit_mps2", g_tol}, {"pass", g_pass},
                  {"h_min_m", hmin}, {"h_max_m", hmax}, {"model", cd.gravity_note}};
  j["outliers"] = cd.outliers;
  j["steps"] = res.integration.stats.steps;
  std::vector<double> times(K + 1);
  for (long k = 0; k <= K; ++k) times[k] = 0.1 * static_cast<double>(k);
  j["t"] = times;
  for (const auto& r : results) {
    nlohmann::json c;
    c["unit"] = r.def.unit;
    c["used"] = r.used;
    c["excluded"] = r.excluded;
    c["missing"] = r.missing;
    c["ours"] = r.ours;
    c["median"] = r.med;
    c["spread"] = r.spread;
    c["tools"] = r.tools;
    c["max_diff"] = r.max_diff;
    c["t_max_diff"] = r.t_max_diff;
    c["max_spread"] = r.max_spread;
    c["max_spread_all"] = r.max_spread_all;
    c["digits_floor"] = r.max_floor;
    c["tolerance"] = r.tol;
    c["pass"] = r.pass;
    c["nearest"] = r.nearest;
    c["nearest_diff"] = r.nearest_diff;
    j["columns"][r.def.ref] = c;
  }
  return balsim::validation::write_check_report(out, "nesc_" + tag, md.str(), j, all, quiet,
                                                "nesc case " + std::to_string(case_id) + (wgs84 ? " (WGS-84)" : ""));
}

}  // namespace

int main(int argc, char** argv) {
  int case_id = 0;
  fs::path data, out = "validation-out";
  bool quiet = false, wgs84 = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--case") case_id = std::stoi(next());
      else if (a == "--data") data = next();
      else if (a == "--out") out = next();
      else if (a == "--quiet") quiet = true;
      else if (a == "--earth") {
        const std::string e = next();
        if (e != "wgs84" && e != "flat") throw std::runtime_error("--earth: expected flat or wgs84, got " + e);
        wgs84 = e == "wgs84";
      }
      else { std::cerr << "usage: nesc_check --case N --data DIR --out DIR [--earth wgs84] [--quiet]\n"; return 2; }
    } catch (const std::exception& e) { std::cerr << e.what() << "\n"; return 2; }
  }
  try {
    return run(case_id, data, out, quiet, wgs84);
  } catch (const std::exception& e) {
    std::cerr << "nesc_check: " << e.what() << "\n";
    return 2;
  }
}
