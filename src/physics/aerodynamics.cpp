#include "balsim/physics/aerodynamics.hpp"

#include <algorithm>
#include <cmath>

#include "balsim/physics/flow_angle.hpp"
#include "balsim/physics/table.hpp"

namespace balsim {

Aerodynamics::Aerodynamics(const AeroSpec& spec, const ListingPhysics& listing) { assign(spec, listing); }

void Aerodynamics::assign(const AeroSpec& spec, const ListingPhysics& listing) {
  spec_ = spec;  // copy-assignment: the Mach table's storage is reused
  extrapolate_mach_ = listing.table_extrapolation;
  fin_roll_arm_ = !listing.no_fin_roll_arm;
  if (spec_.cn_beta.empty()) spec_.cn_beta = spec_.cn_alpha;
  sin_pf_ = std::sin(spec_.pf_phi_rad);
  cos_pf_ = std::cos(spec_.pf_phi_rad);
  cy0_fin_ = -spec_.pf_cl_alpha * spec_.pf_cant_rad * sin_pf_;               // (2.4,9a)
  cz0_fin_ = -spec_.pf_cl_alpha * spec_.pf_cant_rad * cos_pf_;               // (2.4,9b)
  cy_alpha_fin_ = -spec_.pf_efficiency * spec_.pf_cl_alpha * sin_pf_;        // (2.4,10a)
  cz_alpha_fin_ = -spec_.pf_efficiency * spec_.pf_cl_alpha * cos_pf_;        // (2.4,10b)
  l_p_ = spec_.clp_length_m.value_or(spec_.ref_diameter_m);
  l_q_ = spec_.cmq_length_m.value_or(spec_.ref_diameter_m);
  l_r_ = spec_.cnr_length_m.value_or(spec_.ref_diameter_m);
}

std::vector<double> Aerodynamics::mach_kinks() const {
  const auto& s = spec_;
  const std::size_t n = s.mach.size();
  std::vector<double> kinks;
  if (n < 2) return kinks;
  const std::vector<double>* cols[] = {&s.cd, &s.cn_alpha, &s.cn_beta, &s.xcp_m};
  // Slope of segment i of every column; beyond the ends 0 (held) unless extrapolated.
  const auto slope = [&](const std::vector<double>& y, std::size_t i) { return (y[i + 1] - y[i]) / (s.mach[i + 1] - s.mach[i]); };
  for (std::size_t k = 0; k < n; ++k) {
    if (extrapolate_mach_ && (k == 0 || k == n - 1)) continue;
    bool jump = false;
    for (const auto* y : cols) {
      const double left = k == 0 ? 0.0 : slope(*y, k - 1), right = k == n - 1 ? 0.0 : slope(*y, k);
      // Straight through up to the rounding of the slopes (relative 1e-12; decimal tables that
      // are collinear give slopes a few ulps apart).
      jump = jump || std::abs(left - right) > 1e-12 * (std::abs(left) + std::abs(right));
    }
    if (jump && s.mach[k] > 0.0) kinks.push_back(s.mach[k]);
  }
  return kinks;
}

void Aerodynamics::evaluate(const AeroInput& in, AeroOutput& out) const noexcept {
  const double u = in.airspeed_B.x(), v = in.airspeed_B.y(), w = in.airspeed_B.z();
  const double Vxz = std::sqrt(u * u + w * w);                               // (2.4,7)
  const double V = std::sqrt(u * u + v * v + w * w);                         // (2.4,3)
  out.V = V;
  out.mach = V / in.sound_speed;
  out.qbar = 0.5 * in.density * V * V;                                       // (2.4,2)
  // ATAN(a/b) of the listing; b = 0 → atan2(a, 0) (±90°, or 0 for 0/0) instead of a NaN.
  const auto listing_atan = [](double a, double b) { return b != 0.0 ? std::atan(a / b) : std::atan2(a, 0.0); };
  const auto angle = [&](double a, double b) {
    switch (in.angles) {
      case AngleRule::ListingAtan: return listing_atan(a, b);  // statement 912
      case AngleRule::Zero: return 0.0;                        // statement 913
      case AngleRule::Atan2: break;
    }
    return flow_angle(a, std::abs(b));  // atan2(a, |b|): |u| continuous through ±180° (see header)
  };
  out.alpha = angle(w, u);                                                   // (2.4,6a)
  out.beta = angle(v, Vxz);                                                  // (2.4,6b)

  const auto& s = spec_;
  const std::size_t n = s.mach.size();
  double cd, cna, cnb, xcp;
  if (n == 1) {
    cd = s.cd[0]; cna = s.cn_alpha[0]; cnb = s.cn_beta[0]; xcp = s.xcp_m[0];
  } else {
    // One segment search serves all four columns; held constant beyond the table ends.
    // INTEQ (listing switch): the end segments extrapolated linearly.
    const double m = extrapolate_mach_ ? out.mach : std::clamp(out.mach, s.mach.front(), s.mach.back());
    const std::size_t i = segment_index(s.mach, m);
    const double f = (m - s.mach[i]) / (s.mach[i + 1] - s.mach[i]);
    auto lerp = [&](const std::vector<double>& y) { return y[i] + f * (y[i + 1] - y[i]); };
    cd = lerp(s.cd); cna = lerp(s.cn_alpha); cnb = lerp(s.cn_beta); xcp = lerp(s.xcp_m);
  }
  cd *= s.fxcd * in.plume_drag;                        // FXCD (A1.2 item 28), TCCD (item 68)
  cna *= s.fxcn * in.plume_normal;                     // FXCN (item 27), TCCL (item 69)
  cnb *= s.fxcn * in.plume_normal;
  xcp = (xcp + s.dxcp_m) * in.plume_cp;                // DXCP (item 26), TCCP (item 70)
  out.cd = cd; out.cn_alpha = cna; out.cn_beta = cnb; out.xcp_m = xcp;

  const double qS = out.qbar * s.ref_area_m2;
  const double X = -cd * qS;                                                 // (2.4,1a)
  const double Ynom = -cnb * out.beta * qS;                                  // (2.4,1b) nominal
  const double Znom = -cna * out.alpha * qS;                                 // (2.4,1c) nominal
  out.drag_N = -X;

  // Nominal force acts at the centre of pressure on the axis; moment about the actual cg.
  // DragAxis::Airspeed (balsim addition): the C_D force opposite the airspeed instead of along −x_B.
  const Vec3 F_drag = s.drag_axis == DragAxis::Airspeed && V > 0.0 ? Vec3(in.airspeed_B * (X / V))
                                                                   : Vec3(X, 0.0, 0.0);
  const Vec3 F_nom = F_drag + Vec3(0.0, Ynom, Znom);
  const Vec3 r_cp = R_to_B(Vec3(xcp, 0.0, 0.0) - in.cg_R);
  Vec3 M = r_cp.cross(F_nom);                                                // (2.4,13) arm terms
  Vec3 F = F_nom;

  if (s.pf_cl_alpha != 0.0) {
    const double w_fin = w * cos_pf_ + v * sin_pf_;                          // (2.4,11)
    const double a_fin = angle(w_fin, u);                                    // (2.4,12)
    const Vec3 dF(0.0, qS * (cy_alpha_fin_ * a_fin + cy0_fin_), qS * (cz_alpha_fin_ * a_fin + cz0_fin_));
    const Vec3 r_fin = R_to_B(Vec3(s.pf_x_m, 0.0, 0.0) - in.cg_R);
    Vec3 dM = r_fin.cross(dF);
    // r_fin × ΔF has a roll part when the cg is off the axis; neither (2.4,13a) nor the listing
    // (AL, seed 1708) has it: dropped with the listing switch.
    if (!fin_roll_arm_) dM.x() = 0.0;
    M += dM;
    F += dF;
  }

  // Damping: C q S l²/(2V) · rate = ¼ ρ V S l² · C · rate   (finite as V → 0), l per axis.
  const double b = s.ref_diameter_m;
  const double k0 = 0.25 * in.density * V * s.ref_area_m2;
  const double kp = k0 * l_p_ * l_p_, kq = k0 * l_q_ * l_q_, kr = k0 * l_r_ * l_r_;
  M.x() += s.clp * in.w_B.x() * kp + s.cl_delta * s.fin_cant_rad * qS * b;     // (2.4,13a)
  M.y() += s.cmq * in.w_B.y() * kq;                                            // (2.4,13b)
  M.z() += s.cnr * in.w_B.z() * kr;                                            // (2.4,13c)
  if (s.clr != 0.0) M.x() += s.clr * in.w_B.z() * kp;  // cross terms (balsim addition)
  if (s.cnp != 0.0) M.z() += s.cnp * in.w_B.x() * kr;
  out.force_B = F;
  out.moment_B = M;
}

}  // namespace balsim
