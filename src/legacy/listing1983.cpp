// balsim — the data switches of `physics: listing1983` (include/balsim/legacy/listing1983.hpp).
#include "balsim/legacy/listing1983.hpp"

#include <numbers>

#include "balsim/error.hpp"

namespace balsim {

namespace {

constexpr double kFt = 0.3048;
// DATA CNVRG, CNVGR, GRVO /57.296, 0.017453, 32.174/ (seed 1144; decimal points lost in the OCR).
constexpr double kCnvgr = 0.017453, kCnvrg = 57.296, kGrvo = 32.174;
/// An angle the deck gives in degrees: the listing's radians / the exact radians.
constexpr double kAngle = kCnvgr / (std::numbers::pi / 180.0);
/// A per-degree coefficient the listing multiplies by CNVRG: its per-radian value / the exact one.
constexpr double kPerDeg = kCnvrg / (180.0 / std::numbers::pi);
/// A deck weight W lb: the listing's mass W/GRVO slug / the exact mass W·0.45359237 kg
/// (= g0/GRVO with g0 = 9.80665 m/s² = 32.17404856 ft/s²).
constexpr double kMass = (9.80665 / kFt) / kGrvo;

void five_digit_constants(Vehicle& v) {
  LaunchSpec& l = v.launch;  // PHI = PHIO*CNVGR … R = RO*CNVGR (seed 1193–1198)
  for (double* a : {&l.theta0_rad, &l.psi0_rad, &l.phi0_rad, &l.p0_radps, &l.q0_radps, &l.r0_radps}) *a *= kAngle;
  v.airframe.cg.phi_rad *= kAngle;  // PCGTP*CNVGR, PCGPL*CNVGR (seed 1214–1217)
  v.payload.cg.phi_rad *= kAngle;
  v.airframe.mass_kg *= kMass;      // WGTO = WTAPE + WPLD, XMASS = WGHT/GRVO (seed 1203, 1603)
  v.payload.mass_kg *= kMass;
  for (MotorType& m : v.motor_types) {
    m.case_mass_kg *= kMass;        // WTE, WTPR weights, /GRVO
    m.propellant_mass_kg *= kMass;
    // WTSD = −THR/(CTHR·SPIMP·CTHRT) is a weight flow [lb/s]; as a mass flow it is kMass times
    // T/(Isp·g0): the same as an Isp smaller by kMass.
    m.isp_s /= kMass;
  }
  for (Stage& s : v.stages) {       // PTHR, DTHR, ATHR, PPROP, PEMPT ×CNVGR (seed 1237–1266)
    for (double* a : {&s.thrust_point.phi_rad, &s.thrust_theta_rad, &s.thrust_delta_rad,
                      &s.case_cg.phi_rad, &s.propellant_cg.phi_rad})
      *a *= kAngle;
  }
  AeroSpec& a = v.aero;
  a.pf_phi_rad *= kAngle;           // PHIFR = PHFIN*CNVGR (seed 1300)
  // QSVRF = QSREF·B·B·CNVRG/(2·VR) (CLP, CMQ); FAZ = −CNA·ALPHA·QSREF·CNVRG·FXCN;
  // CYFIA = −FIFAC·CLFIN·SIPHF·CNVRG (seed 1307, 1695–1703). CLDA·DELTF and CLFIN·DDFIN are
  // products per degree × degrees: no constant, nothing to rescale.
  for (double* c : {&a.clp, &a.cmq, &a.cnr, &a.pf_efficiency}) *c *= kPerDeg;
  for (double& c : a.cn_alpha) c *= kPerDeg;
  for (double& c : a.cn_beta) c *= kPerDeg;
}

}  // namespace

void apply_listing1983(Vehicle& v, const ListingPhysics& switches) {
  if (v.listing.any()) return;  // already applied
  v.listing = switches;
  if (switches.five_digit_constants) five_digit_constants(v);
  if (switches.imperial_atmosphere) {
    // ATMOS: the troposphere law at every altitude, with its own constants (Atmosphere reads
    // the switch); G = 32.1741·R², R = RE/(ALT + RE), RE = 20855531 ft (seed 2318, 2333).
    v.atmosphere.model = AtmosphereModel::Legacy1962;
    v.gravity = {GravityModel::InverseSquare, 32.1741 * kFt, 20855531.0 * kFt};
  }
}

bool parse_physics_name(const std::string& name, const std::string& key) {
  if (name == "balsim") return false;
  if (name == "listing1983") return true;
  throw InputError(key, "'" + name + "'; expected balsim or listing1983");
}

}  // namespace balsim
