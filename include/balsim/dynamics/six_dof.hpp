// balsim — the 6-DOF right-hand side: one pure state-vector function (SM 1081 §2.3).
//
// `SixDof` owns the immutable models built from a validated Vehicle and implements
// OdeSystem::rhs as a const function of (t, y, branch). Its one mutation is assign(v), which
// re-points it at another vehicle in place (models rebuilt into their own storage; no
// allocation for a vehicle of the same shape) — between two assignments it is as immutable as
// one constructed from that vehicle, and every evaluation is bit-identical to it. `evaluate()` computes every
// derived quantity of a flight point (forces, moments, angles, mass properties,
// atmosphere) — the rhs and the output writers both call it, so what is written is
// exactly what was integrated.
//
// Formulations (A1.2 item 1, NOROL):
//   General       F_B, full inertia tensor:  m(v̇ + ω×v) = A + T + m L_BI g   (2.3,13)/(2.3,16)
//                 I ω̇ = M_A + M_T − İ ω − ω × (I ω)                          (2.3,15)/(2.3,17)
//   Axisymmetric  F_B, principal axes (products dropped), (2.3,23) — (2.3,23a) is printed with
//                 (I_xx − I_yy); the listing (HCA = (XIZ−XIY)·Q·R) and Euler's equations have
//                 (I_zz − I_yy): we use the latter.
//   Nonrolling    F_B' (does not roll; ω_B' = (0, q', r')), (2.3,28–31), with the spin p and the
//                 roll angle σ of F_B about x relative to F_B' (σ̇ = p) carried so that forces can be
//                 evaluated on the real body. Unlike the printed (2.3,29b–c), which drop them, the
//                 gyroscopic terms ∓ I_xx p r', ± I_xx p q' are kept: ḣ + ω_B' × h = M with
//                 h = (I_xx p, I_yy q', I_yy r'). So the three formulations agree on an axisymmetric
//                 vehicle (tested); the printed form is SuppliedTerms::printed_nonrolling (legacy loop).
// Earth (physics/earth.hpp, docs/earth.md): on the flat Earth F_I is inertial and the equations
// are the report's. On the rotating WGS-84 Earth F_I is the launch site's NED frame, fixed to
// the Earth (rate Ω): v and ω are relative to F_I, and
//   v̇_F = F_F/m − ω_F × v_F + L_FI (g_I − 2 Ω_I × v_I)      (g_I: normal gravity incl. centrifugal)
//   I ω̇ = M − İ ω − ω_f × I ω + ΔM,  ΔM = −İ Ω − (ω_f + Ω) × I (ω + Ω) + ω_f × I ω + I (ω_f × Ω)
// (Euler's equations for the inertial rate ω + Ω written for the relative rate ω; ω_f the rate
// of F_F relative to F_I, Ω = L_FI Ω_I; derivation in docs/earth.md).
// Kinematics: ṙ_I = L_BIᵀ v_B (2.3,19); attitude by quaternion q̇ = ½ q ⊗ (0, ω) or Euler rates
// (2.3,20)/(2.3,31). Launcher constraint (2.7) per LaunchMode (physics/launcher.hpp).
// Propellant: ṁ_prop,i = −flow_i(t) (2.5,4); flows are functions of t only (propulsion.hpp).
#pragma once

#include <array>
#include <limits>
#include <memory>

#include "balsim/dynamics/state_layout.hpp"
#include "balsim/integrators/ode_system.hpp"
#include "balsim/model/vehicle.hpp"
#include "balsim/physics/aerodynamics.hpp"
#include "balsim/physics/atmosphere.hpp"
#include "balsim/physics/earth.hpp"
#include "balsim/physics/frames.hpp"
#include "balsim/physics/gravity.hpp"
#include "balsim/physics/launcher.hpp"
#include "balsim/physics/mass_properties.hpp"
#include "balsim/physics/propulsion.hpp"
#include "balsim/physics/wind.hpp"

namespace balsim {

inline constexpr std::size_t kMaxStages = 10;
/// The longest state vector (StateLayout: 13 + the roll angle + one propellant mass per stage).
inline constexpr std::size_t kMaxStateSize = 14 + kMaxStages;

/// Everything known about one flight point. SI units; frames in the names.
struct FlightPoint {
  FlightPoint() = default;
  /// SixDof::rhs()'s point: every Eigen member, here and in the models' results, left
  /// uninitialised (physics/no_init.hpp); rhs() writes each member before it reads it.
  explicit FlightPoint(NoInit)
      : r_I(), earth(no_init), v_I(), v_B(), w_B(), L_BI(), airspeed_B(), wind_I(), aero(no_init),
        thrust(no_init), mass(no_init), force_B(), moment_B(), accel_I() {}
  double t = 0.0;
  LaunchMode mode = LaunchMode::Free;
  Vec3 r_I = Vec3::Zero();          ///< cg position, F_I [m]
  double altitude_m = 0.0;          ///< above sea level (WGS-84: above the ellipsoid) [m]
  double height_m = 0.0;            ///< above the launch point [m]
  double hdot_mps = 0.0;            ///< rate of climb ḣ [m/s] (flat: −ż_I)
  EarthPoint earth;                 ///< the Earth model at r_I (physics/earth.hpp)
  Vec3 v_I = Vec3::Zero();          ///< ground velocity (relative to the Earth), F_I [m/s]
  Vec3 v_B = Vec3::Zero();          ///< ground velocity, F_B (body) [m/s]
  Vec3 w_B = Vec3::Zero();          ///< body rates (p, q, r) relative to F_I, F_B [rad/s]
  Mat3 L_BI = Mat3::Identity();     ///< body attitude, F_I → F_B
  EulerAngles euler;                ///< body Euler angles [rad]
  Vec3 airspeed_B = Vec3::Zero();   ///< V_B = v_B − L_BI W_I [m/s]
  Vec3 wind_I = Vec3::Zero();       ///< [m/s]
  AtmosphereState atm{};
  double gravity_mps2 = 0.0;
  double rail_s_m = 0.0;            ///< distance along the rail (2.7,3) [m]
  AeroOutput aero;
  ThrustOutput thrust;
  MassProperties mass;
  std::array<double, kMaxStages> flow_kgps{};  ///< propellant flow per stage
  double udot_free = 0.0;           ///< free axial acceleration before the rail clamp [m/s²]
  Vec3 force_B = Vec3::Zero();      ///< total external force incl. gravity, F_B [N]
  Vec3 moment_B = Vec3::Zero();     ///< total moment about the cg, F_B [N·m]
  Vec3 accel_I = Vec3::Zero();      ///< cg acceleration in F_I [m/s²]
};

/// The aerodynamic model's input at a flight point (airspeed, rates, air data, cg, the burning
/// stage's plume factors; α, β by atan2), as SixDof evaluates it outside the legacy loop.
inline AeroInput aero_input(const FlightPoint& fp) noexcept {
  AeroInput ai;
  ai.airspeed_B = fp.airspeed_B;
  ai.w_B = fp.w_B;
  ai.density = fp.atm.density_kgpm3;
  ai.sound_speed = fp.atm.sound_speed_mps;
  ai.cg_R = fp.mass.cg_R;
  ai.plume_drag = fp.thrust.plume_drag;
  ai.plume_normal = fp.thrust.plume_normal;
  ai.plume_cp = fp.thrust.plume_cp;
  return ai;
}

/// Terms a caller supplies in place of what SixDof::evaluate() computes at (t, y): for a scheme
/// that evaluates the same equations with some terms held from another point (the 1983 main
/// loop, include/balsim/legacy/legacy_pass.hpp). SI units.
struct SuppliedTerms {
  const MassProperties* mass = nullptr;                  ///< required: mass, cg, inertia and its rate
  const ThrustOutput* thrust = nullptr;                  ///< required: thrust force and moment about mass->cg_R
  const std::array<double, kMaxStages>* flow_kgps = nullptr;  ///< required: propellant flow per stage
  double plume_drag = 1.0, plume_normal = 1.0, plume_cp = 1.0;  ///< the aerodynamic plume factors
  AngleRule angles = AngleRule::Atan2;                   ///< α, β rule of the aerodynamic model
  /// Non-rolling only: forces evaluated in F_B' itself and (2.3,29b–c) as printed, without the
  /// gyroscopic terms ∓ I_xx p r', ± I_xx p q'.
  bool printed_nonrolling = false;
  /// false: the output-only quantities fp.euler, fp.accel_I and fp.rail_s_m are left at their
  /// defaults (as rhs() does); every other member and ydot are the same bit for bit.
  bool outputs = true;
};

class SixDof final : public OdeSystem {
 public:
  /// Validates `v` (throws InputError; also a launch state outside a model's range, e.g.
  /// launch.altitude_m above the atmosphere's ceiling) and builds the models. The vehicle is copied.
  explicit SixDof(const Vehicle& v);

  /// Re-points the system at `v` in place — the one mutation a SixDof has, for a caller that
  /// flies many vehicles in turn on one thread (studies::FlightEngine): the vehicle is
  /// copy-assigned and every model rebuilt into its own storage, with the constructor's checks
  /// in its order. Afterwards the system is exactly what SixDof(v) would be (every evaluation
  /// bit-identical; nothing of the previous vehicle is kept, no cache). When `v` has the shape
  /// of the vehicle before it (stage count, table lengths, string lengths no longer) and is
  /// valid, nothing is allocated. Throws as the constructor; after a throw the system must be
  /// assigned a valid vehicle before it is used again. Not while another thread evaluates it.
  void assign(const Vehicle& v);

  std::size_t size() const override { return layout_.size; }
  void rhs(double t, ConstVec y, Vec ydot, const Branch& branch) const override;
  void project(Vec y) const override;

  /// All derived quantities at (t, y) on `branch`; fills ydot when non-empty.
  void evaluate(double t, ConstVec y, const Branch& branch, FlightPoint& fp, Vec ydot = {}) const;
  /// The same without the output-only quantities: fp.euler keeps its default (the event
  /// functions' form; every other member equals evaluate()'s bit for bit).
  void evaluate_dynamics(double t, ConstVec y, const Branch& branch, FlightPoint& fp) const;

  /// rhs() that also keeps its flight point: ydot is rhs()'s bit for bit (with the same checks and
  /// exceptions), fp is evaluate_dynamics()'s at the same point bit for bit (every member the
  /// event functions read). For an integrator that evaluates the rhs and then the event
  /// functions at one point (Problem::shared_evaluation, docs/integrators.md).
  void rhs_keeping_point(double t, ConstVec y, Vec ydot, const Branch& branch, FlightPoint& fp) const;

  /// The same with mass properties, thrust and flows taken from `terms` instead of being
  /// computed at (t, y), and its aerodynamic and non-rolling choices. A null mass, thrust or
  /// flow pointer is a std::invalid_argument.
  void evaluate(double t, ConstVec y, const Branch& branch, FlightPoint& fp, Vec ydot,
                const SuppliedTerms& terms) const;

  /// Initial state vector and launch mode (Held / Sliding / Free) from the vehicle's launch spec.
  std::vector<double> initial_state() const;
  /// The same into `y` (size() values; std::invalid_argument otherwise). No allocation.
  void initial_state(Vec y) const;
  LaunchMode initial_mode() const;

  const Vehicle& vehicle() const noexcept { return vehicle_; }
  const StateLayout& layout() const noexcept { return layout_; }
  const Propulsion& propulsion() const noexcept { return *propulsion_; }
  const MassModel& mass_model() const noexcept { return *mass_; }
  const Atmosphere& atmosphere() const noexcept { return atmosphere_; }
  const Aerodynamics& aerodynamics() const noexcept { return aero_; }
  const Wind& wind() const noexcept { return wind_; }
  const Earth& earth() const noexcept { return earth_; }

 private:
  /// InputError unless the launch state lies inside every model's range and gives a finite
  /// derivative: launch.altitude_m in the atmosphere's flight range, finite forces at t = 0.
  void check_launch_state() const;
  /// The constructor's and assign()'s common part, after the vehicle and the environment
  /// models are in place: validation, the mass and propulsion models, the launch checks.
  void build();
  /// rhs_only: output-only quantities (fp.euler) are skipped (rhs(), evaluate_dynamics());
  /// keep_point: with ydot, the flight point is still completed as evaluate_dynamics()'s.
  void evaluate_impl(double t, ConstVec y, const Branch& branch, FlightPoint& fp, Vec ydot,
                     const SuppliedTerms* supplied, bool rhs_only = false, bool keep_point = false) const;
  /// True when the forces, moments and `ydot` are finite, in one sum (or, rarely, when a sum
  /// of finite terms overflows); src/dynamics/six_dof_finite.cpp.
  static bool finite_terms(const FlightPoint& fp, ConstVec ydot) noexcept;
  /// OutOfModelRange naming the term unless the forces, moments and `ydot` are finite: called
  /// by rhs() and evaluate_dynamics() when finite_terms() is false.
  void require_finite(const FlightPoint& fp, ConstVec ydot) const;

  Vehicle vehicle_;
  StateLayout layout_;
  Atmosphere atmosphere_;
  Gravity gravity_;
  Earth earth_;
  Wind wind_;
  Aerodynamics aero_;
  std::unique_ptr<MassModel> mass_;
  std::unique_ptr<Propulsion> propulsion_;
};

}  // namespace balsim
