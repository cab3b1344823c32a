// balsim — rail launcher constraint (SM 1081 §2.7, (2.7,1)–(2.7,3)).
//
// While the vehicle is on the rail (s ≤ s_G) its motion is constrained to the launch
// direction: v̇_B = ẇ_B = ṗ = q̇ = ṙ = 0 (2.7,1a), v, w, p, q, r hold their initial values
// (2.7,2; non-zero for a moving ship launcher), and u̇_B ≥ 0: it cannot slide backwards
// (2.7,1b). s = |r_I − (x_I0, y_I0, 0)| (2.7,3).
//
// Modes (Branch::mode), changed only by event handlers:
//   Held    — on the rail, the free u̇ is ≤ 0 (not yet enough thrust): u̇ = 0.
//   Sliding — on the rail and moving along it: u̇ = free u̇.
//   Free    — off the rail (s_G = 0 → free from t = 0).
// The switch Held → Sliding is the state event "liftoff" (free u̇ rises through 0), and
// Sliding → Free the state event "rail_exit" (s − s_G rises through 0), so the kinks of
// (2.7,1b) and of the constraint release are located exactly instead of being stepped over.
#pragma once

#include "balsim/model/vehicle.hpp"
#include "balsim/physics/frames.hpp"

namespace balsim {

enum class LaunchMode : int { Free = 0, Held = 1, Sliding = 2 };

/// Distance moved along the rail (2.7,3) [m].
inline double rail_distance(const LaunchSpec& l, const Vec3& r_I) noexcept {
  return std::sqrt((r_I.x() - l.x0_m) * (r_I.x() - l.x0_m) + (r_I.y() - l.y0_m) * (r_I.y() - l.y0_m) +
                   r_I.z() * r_I.z());
}

/// Applies the constraint to the body-frame accelerations. `vdot_B` is the free
/// acceleration (2.3,16), `wdot_B` the free angular acceleration; both overwritten.
inline void apply_rail_constraint(LaunchMode mode, Vec3& vdot_B, Vec3& wdot_B) noexcept {
  if (mode == LaunchMode::Free) return;
  vdot_B.y() = 0.0;                           // (2.7,1a)
  vdot_B.z() = 0.0;
  wdot_B.setZero();
  if (mode == LaunchMode::Held) vdot_B.x() = 0.0;  // (2.7,1b): free u̇ ≤ 0 → held
}

}  // namespace balsim
