// balsim — quasi-steady aerodynamic model (SM 1081 §2.4, (2.4,1)–(2.4,13)).
//
// Inputs are the airspeed vector in F_B (V_B = V_E,B − L_BI W_I, (2.4,4)), body rates,
// air density and speed of sound, the current cg in F_R and the plume factors of the
// burning stage (TCCD, TCCL, TCCP; A1.2 items 68–70). Outputs: force and moment about the
// cg in F_B [N, N·m].
//   α = atan2(w, |u|)        (2.4,6a)  — the angle between the flow and the body's axis LINE:
//                            = the report's arctan(w/u) for u > 0 (bit for bit), and continuous
//                            through u = 0 and ±180° (tail slide, tumbling), where atan2(w, u)
//                            jumps by 2π and the normal force by 2π·C_Nα·q̄S. For u < 0 the
//                            normal force −C_Nα α q̄S still opposes the crossflow w, acts at the
//                            same x_ac (so a statically stable body flying tail first is turned
//                            round), and the axial force X stays −C_D q̄S along −x_B (the tables
//                            describe forward flight; drag_axis: airspeed puts it opposite V_B).
//                            docs/models/flight-limits.md.
//   β = atan2(v, √(u²+w²))   (2.4,6b)  (continuous: √(u²+w²) ≥ 0)
//   X = −C_D q S                                   (2.4,1a), C_D·FXCD·TCCD
//     (drag_axis: airspeed — balsim addition — puts this force opposite V_B instead: −C_D q S V_B/V)
//   Y_nom = −C_Nβ β q S,  Z_nom = −C_Nα α q S       (2.4,1b–c), C_yβ = −C_Nβ, C_zα = −C_Nα (listing)
//   pseudo fin: ΔY = q S (C_yα,fin α_fin + C_y0,fin), ΔZ = q S (C_zα,fin α_fin + C_z0,fin)  (2.4,9–12)
//   moments (2.4,13) as exact cross products r × F about the actual cg:
//     nominal force at the centre of pressure (x_ac, 0, 0)_R, pseudo-fin force at (x_ac,fin, 0, 0)_R,
//     r_B = L_BR (p_R − cg_R); damping L += C_lp p q S l_p²/(2V), M += C_mq q q S l_q²/(2V),
//     N += C_nr r q S l_r²/(2V), each with its own reference length (default b; AeroSpec), and the
//     optional cross terms L += C_lr r q S l_p²/(2V), N += C_np p q S l_r²/(2V); written as
//     ¼ ρ V S l² · C · rate, so V → 0 needs no guard (no division by V: the damping vanishes
//     linearly with the airspeed); fin cant L += C_lδ δ q S b. The rates are the body's relative to
//     the air mass: relative to F_I, which on the rotating Earth is Earth-fixed (physics/earth.hpp).
// Per-radian coefficients throughout. At V = 0 every force and moment is exactly zero.
#pragma once

#include <vector>

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/frames.hpp"
#include "balsim/physics/no_init.hpp"

namespace balsim {

/// How α, β and α_fin are formed: atan2(·, |u|) (balsim), the listing's ATAN (statement 912: wrong
/// branch when the airspeed's x-component is negative; u = 0 gives ±90°, or 0 when w = 0 too),
/// or zero (the listing's very first pass, statement 913).
enum class AngleRule { Atan2, ListingAtan, Zero };

struct AeroInput {
  Vec3 airspeed_B = Vec3::Zero();  ///< V_B [m/s]
  Vec3 w_B = Vec3::Zero();         ///< (p, q, r) [rad/s]
  double density = 0.0;            ///< ρ [kg/m³]
  double sound_speed = 340.0;      ///< a [m/s]
  Vec3 cg_R = Vec3::Zero();        ///< current cg, F_R [m]
  double plume_drag = 1.0, plume_normal = 1.0, plume_cp = 1.0;
  AngleRule angles = AngleRule::Atan2;
};

struct AeroOutput {
  AeroOutput() = default;
  explicit AeroOutput(NoInit) : force_B(), moment_B() {}  ///< Eigen members uninitialised (no_init.hpp)
  double V = 0.0, mach = 0.0, qbar = 0.0;   ///< [m/s], [-], [Pa]
  double alpha = 0.0, beta = 0.0;           ///< [rad]
  double cd = 0.0, cn_alpha = 0.0, cn_beta = 0.0, xcp_m = 0.0;  ///< values used (factors applied)
  double drag_N = 0.0;                      ///< −X [N]
  Vec3 force_B = Vec3::Zero();              ///< [N]
  Vec3 moment_B = Vec3::Zero();             ///< about the cg [N·m]
};

class Aerodynamics {
 public:
  /// listing: table_extrapolation (the Mach table extrapolated linearly beyond its ends, INTEQ)
  /// and no_fin_roll_arm (the pseudo-fin force has no roll moment about the cg), the 1983
  /// listing's switches (legacy/listing_physics.hpp).
  explicit Aerodynamics(const AeroSpec& spec, const ListingPhysics& listing = {});
  /// The same model rebuilt in place (SixDof::assign): the Mach table's storage is reused, so
  /// a table no longer than the one it replaces allocates nothing.
  void assign(const AeroSpec& spec, const ListingPhysics& listing = {});
  void evaluate(const AeroInput& in, AeroOutput& out) const noexcept;
  /// The Mach numbers M_k > 0 at which the interpolated coefficients' slope dC/dM jumps (any
  /// of C_D, C_Nα, C_Nβ, x_ac): the interior breakpoints where adjacent segments' slopes differ
  /// and, with the ends held (not `table_extrapolation`), the end points of a sloped end
  /// segment. Increasing. The kinks of the 1983 model's piecewise-linear tables (A1.1 item 7).
  std::vector<double> mach_kinks() const;
  /// True when the pseudo fin contributes (C_Lα,fin ≠ 0).
  bool has_pseudo_fin() const noexcept { return spec_.pf_cl_alpha != 0.0; }
  const AeroSpec& spec() const noexcept { return spec_; }

 private:
  AeroSpec spec_;
  double cy_alpha_fin_ = 0.0, cz_alpha_fin_ = 0.0, cy0_fin_ = 0.0, cz0_fin_ = 0.0, sin_pf_ = 0.0, cos_pf_ = 1.0;
  double l_p_ = 0.0, l_q_ = 0.0, l_r_ = 0.0;  ///< damping reference lengths (roll, pitch, yaw) [m]
  bool extrapolate_mach_ = false, fin_roll_arm_ = true;
};

}  // namespace balsim
