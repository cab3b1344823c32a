#include "balsim/dynamics/six_dof.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "balsim/dynamics/inertia_solve.hpp"
#include "balsim/error.hpp"

namespace balsim {

namespace {

/// Rotation about x by σ: components in F_B' → F_B (F_B is F_B' rolled by σ).
Mat3 roll_BBp(double sigma) {
  const double c = std::cos(sigma), s = std::sin(sigma);
  Mat3 L;
  L << 1, 0, 0,
       0, c, s,
       0, -s, c;
  return L;
}

}  // namespace

SixDof::SixDof(const Vehicle& v)
    : vehicle_(v),
      layout_(StateLayout::make(v.sim.attitude, v.sim.formulation, v.stages.size())),
      atmosphere_(v.atmosphere, v.listing),
      gravity_(v.gravity),
      earth_(v.earth, v.gravity, v.launch),
      wind_(v.wind, v.listing),
      aero_(v.aero, v.listing) {
  build();
}

void SixDof::assign(const Vehicle& v) {
  // The constructor's steps in its order (the same checks, so the same error for a bad
  // vehicle), each model rebuilt into its own storage; copy-assignment reuses the vectors'.
  vehicle_ = v;
  layout_ = StateLayout::make(vehicle_.sim.attitude, vehicle_.sim.formulation, vehicle_.stages.size());
  atmosphere_.assign(vehicle_.atmosphere, vehicle_.listing);
  gravity_ = Gravity(vehicle_.gravity);
  earth_ = Earth(vehicle_.earth, vehicle_.gravity, vehicle_.launch);
  wind_.assign(vehicle_.wind, vehicle_.listing);
  aero_.assign(vehicle_.aero, vehicle_.listing);
  build();
}

void SixDof::build() {
  validate(vehicle_);
  if (vehicle_.stages.size() > kMaxStages)
    throw InputError("stages", "at most " + std::to_string(kMaxStages) + " stages (A1.2 item 54)");
  if (mass_) mass_->assign(vehicle_);
  else mass_ = std::make_unique<MassModel>(vehicle_);
  if (propulsion_) propulsion_->assign(vehicle_);
  else propulsion_ = std::make_unique<Propulsion>(vehicle_);
  if (vehicle_.sim.formulation == Formulation::Nonrolling && !mass_->is_axisymmetric(1e-9))
    throw InputError("simulation.formulation",
                     "'nonrolling' (F_B', NOROL = 1) needs axisymmetric mass and inertia (A1.4.4): "
                     "cg on the axis, no products of inertia, I_yy = I_zz; use 'general'");
  if (vehicle_.sim.formulation == Formulation::Axisymmetric && !mass_->is_axisymmetric(1e-9))
    throw InputError("simulation.formulation",
                     "'axisymmetric' (NOROL = 0) needs axisymmetric mass and inertia (A1.4.4); use 'general'");
  check_launch_state();
}

void SixDof::check_launch_state() const {
  // The launch must lie inside every model's range (an input error, not a flight failure).
  const LaunchSpec& L = vehicle_.launch;
  const double lo = atmosphere_.min_altitude_m(), hi = atmosphere_.flight_ceiling_m();
  if (!(L.altitude_m >= lo && L.altitude_m < hi))
    throw InputError("launch.altitude_m",
                     "got " + message_number(L.altitude_m) + " m, outside the model; expected a launch altitude inside the " +
                         (vehicle_.atmosphere.model == AtmosphereModel::US1976 ? "US1976" : "Legacy1962") +
                         " atmosphere's flight range [" + message_number(lo) + ", " + message_number(hi) + ") m");
  // Absurd but finite speeds or rates (e.g. 1e308) overflow the forces: the launch state must
  // give a finite derivative. Name the largest launch speed or rate as the likely cause.
  std::array<double, kMaxStateSize> y_buf, yd_buf;
  const Vec y(y_buf.data(), layout_.size), yd(yd_buf.data(), layout_.size);
  initial_state(y);
  FlightPoint fp;
  Branch b;
  b.mode = static_cast<int>(LaunchMode::Free);  // unconstrained: the rail must not hide an overflow
  try {
    evaluate_impl(0.0, y, b, fp, yd, nullptr, /*rhs_only=*/true);
  } catch (const OutOfModelRange& e) {
    throw InputError("launch", std::string("the launch state is outside a model's range: ") + e.what());
  }
  bool finite = std::isfinite(fp.aero.qbar) && std::isfinite(fp.aero.mach);
  for (double d : yd) finite = finite && std::isfinite(d);
  if (finite) return;
  const std::array<std::pair<const char*, double>, 6> keys{{{"launch.u_mps", L.u0_mps}, {"launch.v_mps", L.v0_mps},
                                                            {"launch.w_mps", L.w0_mps}, {"launch.p_dps", L.p0_radps},
                                                            {"launch.q_dps", L.q0_radps}, {"launch.r_dps", L.r0_radps}}};
  std::size_t k = 0;
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (std::abs(keys[i].second) > std::abs(keys[k].second)) k = i;
  // Deviations so large that the air itself overflows (a pressure of 1e308 %): the file's key.
  const AtmosphereState& air = fp.atm;
  if (!(std::isfinite(air.temperature_K) && std::isfinite(air.pressure_Pa) && std::isfinite(air.density_kgpm3) &&
        std::isfinite(air.sound_speed_mps)))
    throw InputError("environment.atmosphere_deviations",
                     "the air at the launch altitude (" + message_number(L.altitude_m) + " m) is not finite: T = " +
                         message_number(air.temperature_K) + " K, p = " + message_number(air.pressure_Pa) +
                         " Pa, density = " + message_number(air.density_kgpm3) +
                         " kg/m^3; expected % deviations that keep the temperature and pressure finite");
  // Only a launch value whose square overflows (> √DBL_MAX ≈ 1.3e154) is named; other causes
  // (e.g. a wind of 1e308) are left to fail in flight (exit 3, docs/models/flight-limits.md).
  if (!(std::abs(keys[k].second) > 1e154)) return;
  throw InputError(keys[k].first, "the launch state (u, v, w = " + message_number(L.u0_mps) + ", " +
                                      message_number(L.v0_mps) + ", " + message_number(L.w0_mps) +
                                      " m/s; p, q, r = " + message_number(L.p0_radps) + ", " +
                                      message_number(L.q0_radps) + ", " + message_number(L.r0_radps) +
                                      " rad/s) gives non-finite forces or derivatives at t = 0; expected "
                                      "speeds and rates a flight can start from");
}

std::vector<double> SixDof::initial_state() const {
  std::vector<double> y(layout_.size);
  initial_state(y);
  return y;
}

void SixDof::initial_state(Vec y) const {
  if (y.size() != layout_.size) throw std::invalid_argument("SixDof::initial_state: y.size() != size()");
  const auto& L = vehicle_.launch;
  std::fill(y.begin(), y.end(), 0.0);
  y[layout_.r_I + 0] = L.x0_m;
  y[layout_.r_I + 1] = L.y0_m;
  y[layout_.r_I + 2] = 0.0;
  y[layout_.v_B + 0] = L.u0_mps;
  y[layout_.v_B + 1] = L.v0_mps;
  y[layout_.v_B + 2] = L.w0_mps;
  y[layout_.w_B + 0] = L.p0_radps;
  y[layout_.w_B + 1] = L.q0_radps;
  y[layout_.w_B + 2] = L.r0_radps;
  const EulerAngles e{L.phi0_rad, L.theta0_rad, L.psi0_rad};
  if (layout_.attitude == AttitudeRep::Quaternion) {
    const Quat q = quat_from_euler(e);
    y[layout_.att + 0] = q.w();
    y[layout_.att + 1] = q.x();
    y[layout_.att + 2] = q.y();
    y[layout_.att + 3] = q.z();
  } else {
    y[layout_.att + 0] = e.phi;
    y[layout_.att + 1] = e.theta;
    y[layout_.att + 2] = e.psi;
  }
  // F_B and F_B' coincide initially (§2.2): σ(0) = 0.
  for (std::size_t i = 0; i < layout_.n_stages; ++i) {
    const auto& st = vehicle_.stages[i];
    y[layout_.m_prop + i] = vehicle_.motor_types[st.motor_type].propellant_mass_kg * st.motor_count;
  }
}

LaunchMode SixDof::initial_mode() const {
  if (vehicle_.launch.rail_length_m <= 0.0) return LaunchMode::Free;
  FlightPoint fp;
  std::array<double, kMaxStateSize> y_buf;
  const Vec y(y_buf.data(), layout_.size);
  initial_state(y);
  Branch b;
  b.mode = static_cast<int>(LaunchMode::Held);
  evaluate(0.0, y, b, fp);
  return fp.udot_free > 0.0 ? LaunchMode::Sliding : LaunchMode::Held;
}

void SixDof::project(Vec y) const {
  if (layout_.attitude != AttitudeRep::Quaternion) return;
  double n2 = 0.0;
  for (std::size_t i = 0; i < 4; ++i) n2 += y[layout_.att + i] * y[layout_.att + i];
  const double inv = 1.0 / std::sqrt(n2);
  for (std::size_t i = 0; i < 4; ++i) y[layout_.att + i] *= inv;
}

void SixDof::rhs(double t, ConstVec y, Vec ydot, const Branch& branch) const {
  // Eigen members uninitialised: evaluate_impl writes every member that it or finite_terms reads
  // (not fp.euler, fp.accel_I, fp.rail_s_m, nor on the flat Earth fp.earth's gravity and axes,
  // which nothing here reads).
  FlightPoint fp(no_init);
  evaluate_impl(t, y, branch, fp, ydot, nullptr, /*rhs_only=*/true);
  if (!finite_terms(fp, ydot)) require_finite(fp, ydot);
}

void SixDof::evaluate(double t, ConstVec y, const Branch& branch, FlightPoint& fp, Vec ydot) const {
  evaluate_impl(t, y, branch, fp, ydot, nullptr);
}

void SixDof::evaluate_dynamics(double t, ConstVec y, const Branch& branch, FlightPoint& fp) const {
  evaluate_impl(t, y, branch, fp, {}, nullptr, /*rhs_only=*/true);
  if (!finite_terms(fp, {})) require_finite(fp, {});
}

void SixDof::rhs_keeping_point(double t, ConstVec y, Vec ydot, const Branch& branch, FlightPoint& fp) const {
  evaluate_impl(t, y, branch, fp, ydot, nullptr, /*rhs_only=*/true, /*keep_point=*/true);
  if (!finite_terms(fp, ydot)) require_finite(fp, ydot);
}

void SixDof::evaluate(double t, ConstVec y, const Branch& branch, FlightPoint& fp, Vec ydot,
                      const SuppliedTerms& terms) const {
  if (terms.mass == nullptr || terms.thrust == nullptr || terms.flow_kgps == nullptr)
    throw std::invalid_argument("SixDof::evaluate: SuppliedTerms without mass, thrust or flows");
  evaluate_impl(t, y, branch, fp, ydot, &terms, /*rhs_only=*/!terms.outputs && !ydot.empty());
}

void SixDof::evaluate_impl(double t, ConstVec y, const Branch& branch, FlightPoint& fp, Vec ydot,
                           const SuppliedTerms* supplied, bool rhs_only, bool keep_point) const {
  const StateLayout& S = layout_;
  const Formulation form = vehicle_.sim.formulation;
  const bool nonrolling = form == Formulation::Nonrolling;
  // rhs() alone (a derivative, no flight point kept): the quantities only events and outputs
  // read — fp.accel_I, fp.rail_s_m — are skipped too; evaluate_dynamics() (no ydot) and
  // rhs_keeping_point() keep them.
  const bool bare = rhs_only && !ydot.empty() && !keep_point;
  const double tb = branch.select(t);
  fp.t = t;
  fp.mode = static_cast<LaunchMode>(branch.mode);

  // --- state, in the formulation's frame F_F (F_B, or F_B' when non-rolling) ---
  fp.r_I = Vec3(y[S.r_I], y[S.r_I + 1], y[S.r_I + 2]);
  const Vec3 v_F(y[S.v_B], y[S.v_B + 1], y[S.v_B + 2]);
  const Vec3 w_F(y[S.w_B], y[S.w_B + 1], y[S.w_B + 2]);
  Mat3 L_FI;
  std::optional<EulerTrig> e_trig;  // Euler state: the angles' sin/cos, shared by L_FI and the angle rates
  Eigen::Vector4d q_IF = Eigen::Vector4d::Zero();  // set below when the attitude is a quaternion
  if (S.attitude == AttitudeRep::Quaternion) {
    q_IF = Eigen::Vector4d(y[S.att], y[S.att + 1], y[S.att + 2], y[S.att + 3]);
    L_FI = dcm_IB_from_quat(q_IF).transpose();
  } else {
    e_trig.emplace(EulerAngles{y[S.att], y[S.att + 1], y[S.att + 2]});
    L_FI = dcm_BI(*e_trig);
  }
  const double sigma = S.has_roll ? y[S.roll] : 0.0;
  // Printed non-rolling form: every force evaluated in F_B' itself (attitude of F_B').
  const bool printed = supplied != nullptr && supplied->printed_nonrolling;
  const bool rolled = nonrolling && !printed;  // else F_F = F_B: L_BF = 1, products skipped
  const Mat3 L_BF = rolled ? roll_BBp(sigma) : Mat3::Identity();

  // --- body-frame quantities (the real, rolling body) ---
  fp.L_BI = rolled ? Mat3(L_BF * L_FI) : L_FI;
  if (!rhs_only) fp.euler = euler_from_dcm(fp.L_BI);  // output only: not needed by rhs()
  fp.v_B = rolled ? Vec3(L_BF * v_F) : v_F;
  fp.w_B = rolled ? Vec3(L_BF * w_F) : w_F;  // non-rolling: ω_body = (p, q', r') in F_B' components, rotated to F_B
  fp.v_I = L_FI.transpose() * v_F;                                           // (2.3,18)–(2.3,19)
  earth_.heights(fp.r_I, fp.earth);                                          // flat: h_ASL(0) − z_I
  fp.altitude_m = fp.earth.altitude_m;
  fp.height_m = fp.earth.height_m;
  fp.hdot_mps = earth_.climb_rate(fp.earth, fp.v_I);
  if (!bare) fp.rail_s_m = rail_distance(vehicle_.launch, fp.r_I);  // outputs only (events take it from y)

  // --- environment (2.8), (2.9) ---
  // Outside the flight range the atmosphere is held at its limit for trial stages only: the
  // terminal event "model_range" ends the flight there (docs/models/flight-limits.md). The 1983
  // loop (terms supplied) keeps the model's own OutOfModelRange.
  fp.atm = atmosphere_.at(supplied == nullptr ? atmosphere_.clamp_to_flight_range(fp.altitude_m) : fp.altitude_m);
  if (earth_.flat()) {
    fp.gravity_mps2 = gravity_.at(fp.altitude_m);
    fp.wind_I = wind_.at_I(fp.altitude_m);
  } else {
    fp.gravity_mps2 = fp.earth.gravity_I.norm();
    fp.wind_I = fp.earth.L_IN * wind_.at_I(fp.altitude_m);  // the wind profile is local NED
  }
  fp.airspeed_B = airspeed_B(fp.L_BI, fp.v_B, fp.wind_I);                    // (2.8,1), (2.4,4)

  // --- propulsion flows, mass properties (2.5), thrust (2.6, A2) ---
  const std::size_t ns = S.n_stages;
  std::array<double, kMaxStages> mp{};
  // Listing switch negative_propellant: WGHT = WGHT + WTS(I) weighs a negative WTS as it is
  // (seed ~1560), in every evaluation (the legacy block, and the rows' derived columns).
  const bool negative = vehicle_.listing.negative_propellant;
  for (std::size_t i = 0; i < ns; ++i) mp[i] = negative ? y[S.m_prop + i] : std::max(0.0, y[S.m_prop + i]);
  if (supplied != nullptr) {
    fp.flow_kgps = *supplied->flow_kgps;
    fp.mass = *supplied->mass;
    fp.thrust = *supplied->thrust;
  } else {
    // Each thrust table is read once: the flows for the mass properties, then the thrust about
    // their cg from the same readings.
    std::array<StageReading, kMaxStages> readings;
    propulsion_->read(tb, t, std::span<StageReading>(readings.data(), ns), std::span<double>(fp.flow_kgps.data(), ns));
    std::array<double, kMaxStages> fsmot{};
    const std::size_t nf = vehicle_.listing.multi_motor_simplifications ? ns : 0;  // listing switch
    if (nf != 0) propulsion_->listing_fsmot(t, std::span<double>(fsmot.data(), nf));
    mass_->evaluate(std::span<const double>(mp.data(), ns), std::span<const double>(fp.flow_kgps.data(), ns),
                    fp.mass, std::span<const double>(fsmot.data(), nf));
    propulsion_->evaluate(std::span<const StageReading>(readings.data(), ns), fp.mass.cg_R, fp.thrust);
  }

  // --- aerodynamics (2.4) ---
  AeroInput ai = aero_input(fp);
  if (supplied != nullptr) {
    ai.plume_drag = supplied->plume_drag;
    ai.plume_normal = supplied->plume_normal;
    ai.plume_cp = supplied->plume_cp;
    ai.angles = supplied->angles;
  }
  aero_.evaluate(ai, fp.aero);

  const double m = fp.mass.mass_kg;
  const Vec3 g_B = earth_.flat() ? Vec3(fp.L_BI.col(2) * fp.gravity_mps2)    // L_BI (0, 0, g)ᵀ
                                 : Vec3(fp.L_BI * fp.earth.gravity_I);
  fp.force_B = fp.aero.force_B + fp.thrust.force_B + m * g_B;                // (2.3,9)
  fp.moment_B = fp.aero.moment_B + fp.thrust.moment_B;                       // (2.3,11)

  // --- equations of motion in F_F ---
  const Mat3 L_FB = L_BF.transpose();
  Vec3 F_F = rolled ? Vec3(L_FB * fp.force_B) : fp.force_B;
  Vec3 M_F = rolled ? Vec3(L_FB * fp.moment_B) : fp.moment_B;
  Vec3 vdot = Vec3::Zero(), wdot = Vec3::Zero();
  const Mat3& I = fp.mass.inertia_B;
  const Mat3& Id = fp.mass.inertia_dot_B;
  // Rate of F_F relative to F_I (non-rolling: F_B' does not roll).
  const Vec3 w_frame = nonrolling ? Vec3(0.0, w_F.y(), w_F.z()) : w_F;
  if (!earth_.flat()) {
    // Rotating Earth (header): the Coriolis force −2 m Ω × v and the moment ΔM of the Earth's
    // rate in Euler's equations, both in F_F (the centrifugal term is inside g_I).
    const Vec3 Om_F = L_FI * earth_.omega_I();
    F_F += m * (L_FI * (-2.0 * earth_.omega_I().cross(fp.v_I)));
    M_F += -Id * Om_F - (w_frame + Om_F).cross(I * (w_F + Om_F)) + w_frame.cross(I * w_F) +
           I * w_frame.cross(Om_F);
  }
  switch (form) {
    case Formulation::General: {
      vdot = F_F / m - w_F.cross(v_F);                                       // (2.3,16)
      const Vec3 rhs_w = M_F - Id * w_F - w_F.cross(I * w_F);               // (2.3,15)/(2.3,17)
      wdot = inverse_times(I, rhs_w);                                       // = I.inverse() * rhs_w, bit for bit
      break;
    }
    case Formulation::Axisymmetric: {
      vdot = F_F / m - w_F.cross(v_F);                                       // (2.3,16)
      const double p = w_F.x(), q = w_F.y(), r = w_F.z();
      const double Ixx = I(0, 0), Iyy = I(1, 1), Izz = I(2, 2);
      wdot.x() = (M_F.x() - Id(0, 0) * p - (Izz - Iyy) * q * r) / Ixx;      // (2.3,23a), see header
      wdot.y() = (M_F.y() - Id(1, 1) * q - (Ixx - Izz) * p * r) / Iyy;      // (2.3,23b)
      wdot.z() = (M_F.z() - Id(2, 2) * r - (Iyy - Ixx) * p * q) / Izz;      // (2.3,23c)
      break;
    }
    case Formulation::Nonrolling: {
      const double p = w_F.x(), q = w_F.y(), r = w_F.z();
      const double u = v_F.x(), v = v_F.y(), w = v_F.z();
      vdot.x() = F_F.x() / m - q * w + r * v;                                // (2.3,28a)
      vdot.y() = F_F.y() / m - r * u;                                        // (2.3,28b)
      vdot.z() = F_F.z() / m + q * u;                                        // (2.3,28c)
      const double Ixx = I(0, 0), Iyy = 0.5 * (I(1, 1) + I(2, 2));
      const double Ixxd = Id(0, 0), Iyyd = 0.5 * (Id(1, 1) + Id(2, 2));
      wdot.x() = (M_F.x() - Ixxd * p) / Ixx;                                 // (2.3,29a)
      // Printed form: (2.3,29b–c) without the gyroscopic terms.
      const double gyro = printed ? 0.0 : Ixx * p;
      wdot.y() = (M_F.y() - Iyyd * q - gyro * r) / Iyy;                      // (2.3,29b) + gyroscopic
      wdot.z() = (M_F.z() - Iyyd * r + gyro * q) / Iyy;                      // (2.3,29c) + gyroscopic
      break;
    }
  }
  fp.udot_free = vdot.x();
  apply_rail_constraint(fp.mode, vdot, wdot);                                // (2.7,1)
  // cg acceleration in F_I: d/dt(L_IF v_F) = L_IF (v̇_F + ω_frame × v_F).
  if (!bare) fp.accel_I = L_FI.transpose() * (vdot + w_frame.cross(v_F));  // events and outputs only

  if (ydot.empty()) return;
  for (int k = 0; k < 3; ++k) {
    ydot[S.r_I + k] = fp.v_I[k];                                             // (2.3,19)
    ydot[S.v_B + k] = vdot[k];
    ydot[S.w_B + k] = wdot[k];
  }
  if (S.attitude == AttitudeRep::Quaternion) {
    const Eigen::Vector4d qd = quat_rate(q_IF, w_frame);
    for (int k = 0; k < 4; ++k) ydot[S.att + k] = qd[k];
  } else {
    const Vec3 ed = euler_rates(*e_trig, std::tan(y[S.att + 1]), w_frame);    // (2.3,20) / (2.3,31)
    for (int k = 0; k < 3; ++k) ydot[S.att + k] = ed[k];
  }
  if (S.has_roll) ydot[S.roll] = w_F.x();                                    // σ̇ = p
  for (std::size_t i = 0; i < ns; ++i)
    ydot[S.m_prop + i] = -fp.flow_kgps[i];  // (2.5,4); flow is 0 after exhaustion (a time event)
}

}  // namespace balsim
