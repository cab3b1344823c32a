// balsim — the named state vector layout (no magic indices outside this file).
//
//   r_I    [m]      position of the cg in F_I (x downrange, y right, z DOWN; z = 0 at launch)
//   v_B    [m/s]    ground velocity of the cg, F_B components (u_BE, v_BE, w_BE), (2.3,16)
//                   — in the non-rolling formulation, F_B' components (2.3,28)
//   w_B    [rad/s]  angular velocity (p, q, r) of F_B w.r.t. F_I in F_B; non-rolling:
//                   (p, q', r') — p is the body spin, q', r' are F_B' components (2.3,29)
//   q_IB   [-]      attitude quaternion (w, x, y, z), F_B → F_I        (AttitudeRep::Quaternion)
//   euler  [rad]    (φ, θ, ψ) Euler angles of F_B                     (AttitudeRep::Euler)
//                   — non-rolling: the attitude is that of F_B', (2.3,31)
//   roll   [rad]    non-rolling only: roll angle σ of F_B about x relative to F_B', σ̇ = p
//   m_prop [kg]     propellant mass remaining, one per stage (all of the stage's motors)
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "balsim/integrators/settings.hpp"
#include "balsim/model/vehicle.hpp"

namespace balsim {

struct StateLayout {
  std::size_t r_I = 0;     ///< 3 components
  std::size_t v_B = 3;     ///< 3 components
  std::size_t w_B = 6;     ///< 3 components
  std::size_t att = 9;     ///< 4 (quaternion) or 3 (Euler) components
  std::size_t att_size = 4;
  std::size_t roll = 0;    ///< valid only when has_roll
  bool has_roll = false;
  std::size_t m_prop = 13; ///< n_stages components
  std::size_t n_stages = 0;
  std::size_t size = 13;
  AttitudeRep attitude = AttitudeRep::Quaternion;

  bool operator==(const StateLayout&) const = default;

  static StateLayout make(AttitudeRep rep, Formulation f, std::size_t n_stages) {
    StateLayout L;
    L.attitude = rep;
    L.att_size = rep == AttitudeRep::Quaternion ? 4 : 3;
    std::size_t next = L.att + L.att_size;
    L.has_roll = f == Formulation::Nonrolling;
    if (L.has_roll) L.roll = next++;
    L.m_prop = next;
    L.n_stages = n_stages;
    L.size = next + n_stages;
    return L;
  }

  /// The tolerance group of each component (integrators/settings.hpp): the roll angle and
  /// Euler angles are attitude, like the quaternion.
  std::vector<StateGroup> groups() const {
    std::vector<StateGroup> g(size, StateGroup::Attitude);
    for (int i = 0; i < 3; ++i) {
      g[r_I + i] = StateGroup::Position;
      g[v_B + i] = StateGroup::Velocity;
      g[w_B + i] = StateGroup::Rate;
    }
    for (std::size_t i = 0; i < n_stages; ++i) g[m_prop + i] = StateGroup::Propellant;
    return g;
  }

  /// Component names with units, for diagnostics (solver failure reports).
  std::vector<std::string> names() const {
    std::vector<std::string> n(size);
    const char* pos[] = {"x_I [m]", "y_I [m]", "z_I [m]"};
    const char* vel[] = {"u_B [m/s]", "v_B [m/s]", "w_B [m/s]"};
    const char* rat[] = {"p [rad/s]", "q [rad/s]", "r [rad/s]"};
    for (int i = 0; i < 3; ++i) {
      n[r_I + i] = pos[i];
      n[v_B + i] = vel[i];
      n[w_B + i] = rat[i];
    }
    if (att_size == 4) {
      const char* q[] = {"q_w", "q_x", "q_y", "q_z"};
      for (int i = 0; i < 4; ++i) n[att + i] = q[i];
    } else {
      const char* e[] = {"phi [rad]", "theta [rad]", "psi [rad]"};
      for (int i = 0; i < 3; ++i) n[att + i] = e[i];
    }
    if (has_roll) n[roll] = "roll_BpB [rad]";
    for (std::size_t i = 0; i < n_stages; ++i)
      n[m_prop + i] = "m_prop[" + std::to_string(i) + "] [kg]";
    return n;
  }
};

}  // namespace balsim
