// balsim — mass, cg, inertia tensor and their exact time derivatives (SM 1081 §2.5).
// Model, frames, equations and units: include/balsim/physics/mass_properties.hpp.
#include "balsim/physics/mass_properties.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "balsim/error.hpp"
#include "balsim/physics/motor_layout.hpp"

namespace balsim {

namespace {

/// (|p|² 1 − p pᵀ): the inertia of a unit point mass at p about the origin.
Eigen::Matrix3d point_tensor(const Eigen::Vector3d& p) {
  return p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose();
}

/// `key`: a string literal, or a callable that builds the key (only when it throws).
template <class K>
void require_nonnegative(double value, const K& key) {
  if (!(value >= 0.0)) throw InputError(key_string(key), "must be ≥ 0");
}

/// n doubles of work space, 0: on the stack for up to 16 (every validated vehicle: at most 10
/// stages), else on the heap — the const queries below allocate nothing for a real vehicle.
class Zeros {
 public:
  explicit Zeros(std::size_t n) : n_(n) {
    if (n > a_.size()) v_.assign(n, 0.0);
  }
  std::span<double> span() noexcept { return {n_ > a_.size() ? v_.data() : a_.data(), n_}; }

 private:
  std::size_t n_;
  std::array<double, 16> a_{};
  std::vector<double> v_;
};

}  // namespace

MassModel::MassModel(const Vehicle& v) { assign(v); }

void MassModel::assign(const Vehicle& v) {
  fixed_mass_ = 0.0;
  fixed_S_.setZero();
  fixed_J_.setZero();
  fixed_J_listing_.setZero();
  stages_.clear();  // the vectors keep their storage for the push_backs below
  loaded_.clear();
  ignition_.clear();
  coast_prop_.clear();
  coast_.clear();
  // Fixed masses: airframe (with its own principal inertia), payload, motor cases.
  // fixed_J_listing_: the listing adds no case products for a stage with NMOT ≠ 1 (statement 519).
  const auto add_point = [this](double m, const Eigen::Vector3d& p_B, bool products = true) {
    fixed_mass_ += m;
    fixed_S_ += m * p_B;
    const Eigen::Matrix3d t = m * point_tensor(p_B);
    fixed_J_ += t;
    fixed_J_listing_ += products ? t : Eigen::Matrix3d(t.diagonal().asDiagonal());
  };
  const Airframe& a = v.airframe;
  require_nonnegative(a.mass_kg, "airframe.mass");
  require_nonnegative(a.ixx_kgm2, "airframe.ixx");
  require_nonnegative(a.iyy_kgm2, "airframe.iyy");
  require_nonnegative(a.izz_kgm2, "airframe.izz");
  add_point(a.mass_kg, R_to_B(to_cartesian_R(a.cg)));
  fixed_J_ += Eigen::Vector3d(a.ixx_kgm2, a.iyy_kgm2, a.izz_kgm2).asDiagonal();  // (2.5,2a–c) I_em
  fixed_J_listing_ += Eigen::Vector3d(a.ixx_kgm2, a.iyy_kgm2, a.izz_kgm2).asDiagonal();
  require_nonnegative(v.payload.mass_kg, "payload.mass");
  add_point(v.payload.mass_kg, R_to_B(to_cartesian_R(v.payload.cg)));

  for (std::size_t i = 0; i < v.stages.size(); ++i) {
    const Stage& st = v.stages[i];
    if (st.motor_type < 0 || static_cast<std::size_t>(st.motor_type) >= v.motor_types.size())
      throw InputError(indexed_key("stages", i) + ".motor_type", "no such motor type");
    const MotorType& mt = v.motor_types[static_cast<std::size_t>(st.motor_type)];
    const auto type_key = [&st](const char* what) {
      return [&st, what] { return "motor_types[" + std::to_string(st.motor_type) + "]." + what; };
    };
    require_nonnegative(mt.case_mass_kg, type_key("case_mass"));
    require_nonnegative(mt.propellant_mass_kg, type_key("propellant_mass"));

    const StageLayout layout = expand_stage(st, i);
    const double n = static_cast<double>(layout.count);
    StageMass sm;
    for (const MotorGeometry& m : layout.active()) {
      add_point(mt.case_mass_kg, R_to_B(m.case_cg_R), layout.count == 1);
      const Eigen::Vector3d p = R_to_B(m.propellant_cg_R);
      sm.s += p / n;                 // equal split between the motors
      sm.j += point_tensor(p) / n;
    }
    // The listing's sums per kg (statements 301–320): XIX += WTS·RPROP²·FSMOT,
    // XIY += WTS·(XPROP² + ZPROP²·FSMOT), XIZ += WTS·(XPROP² + YPROP²·FSMOT) at the key motor's
    // propellant cg; the products (320) only for NMOT = 1.
    const Eigen::Vector3d k = R_to_B(layout.motors[0].propellant_cg_R);
    sm.jA = layout.count == 1 ? Eigen::Matrix3d(sm.j) : Eigen::Matrix3d::Zero();
    sm.jA.diagonal() = Eigen::Vector3d(0.0, k.x() * k.x(), k.x() * k.x());
    sm.jB.diagonal() = Eigen::Vector3d(k.y() * k.y() + k.z() * k.z(), k.z() * k.z(), k.y() * k.y());
    sm.sA = Eigen::Vector3d(k.x(), 0.0, 0.0);  // SWDX += DWDX; SWDY += DWDY·FSMOT; SWDZ += DWDZ·FSMOT
    sm.sB = Eigen::Vector3d(0.0, k.y(), k.z());
    stages_.push_back(sm);
    loaded_.push_back(n * mt.propellant_mass_kg);
    ignition_.push_back(st.failed ? std::numeric_limits<double>::infinity() : st.ignition_time_s);
  }

  // Coast configurations (header), with the very code evaluate() runs otherwise; one whose
  // total mass is not positive is left out (evaluate() then throws for it as before).
  const std::size_t n = stages_.size();
  const std::size_t configurations = staging_sequence(work_prop_, work_order_);
  // At most n + 1 configurations whatever stages fail: room for all, so that a later vehicle
  // with more igniting stages than this one (a dispersed no-ignition) needs no new storage.
  coast_prop_.reserve(n * (n + 1));
  coast_.reserve(n + 1);
  work_flow_.assign(n, 0.0);
  for (std::size_t k = 0; k < configurations; ++k) {
    const std::span<const double> prop(work_prop_.data() + k * n, n);
    MassProperties mp;
    try {
      compute(prop, work_flow_, /*flowing=*/false, mp);
    } catch (const OutOfModelRange&) {
      continue;
    }
    coast_prop_.insert(coast_prop_.end(), prop.begin(), prop.end());
    coast_.push_back(mp);
  }
}

void MassModel::evaluate(std::span<const double> propellant_per_stage_kg,
                         std::span<const double> flow_per_stage_kgps, MassProperties& out,
                         std::span<const double> fsmot_per_stage) const {
  if (propellant_per_stage_kg.size() != stages_.size() ||
      flow_per_stage_kgps.size() != stages_.size())
    throw std::invalid_argument("MassModel::evaluate: one propellant mass and flow per stage");
  const bool listing = !fsmot_per_stage.empty();
  if (listing && fsmot_per_stage.size() != stages_.size())
    throw std::invalid_argument("MassModel::evaluate: one FSMOT per stage");
  const std::size_t n = stages_.size();
  const double* P = propellant_per_stage_kg.data();
  bool flowing = false;
  for (std::size_t i = 0; i < n; ++i) flowing |= flow_per_stage_kgps[i] != 0.0;
  if (!flowing && !listing) {
    // A coast configuration (header): the same sums, done once at construction. Masses equal
    // by == are the same number or ±0, which compute() skips alike: the copy is bit-identical.
    // (Only for the exact sums: the listing's per-kg tensors differ.)
    for (std::size_t k = coast_.size(); k-- > 0;) {
      const double* c = coast_prop_.data() + k * n;
      std::size_t i = 0;
      while (i < n && P[i] == c[i]) ++i;
      if (i == n) {
        out = coast_[k];
        return;
      }
    }
  }
  compute(propellant_per_stage_kg, flow_per_stage_kgps, flowing, out, fsmot_per_stage);
}

void MassModel::compute(std::span<const double> propellant_per_stage_kg,
                        std::span<const double> flow_per_stage_kgps, bool flowing, MassProperties& out,
                        std::span<const double> fsmot_per_stage) const {
  const bool listing = !fsmot_per_stage.empty();
  double m = fixed_mass_, m_dot = 0.0;
  Eigen::Vector3d S = fixed_S_, S_dot = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J = listing ? fixed_J_listing_ : fixed_J_, J_dot = Eigen::Matrix3d::Zero();
  Eigen::Vector3d S_dot_listing = Eigen::Vector3d::Zero();  // the listing's SWDX, SWDY, SWDZ (/g)
  // Stages with no propellant left (P = 0) or no flow (F = 0: not burning) add exact zeros,
  // which leave every sum unchanged (none of them ever holds −0: they start at +0 or at the
  // fixed-mass sums, built the same way), so their terms are skipped: bit-identical, and most
  // of the work of a multistage vehicle before ignition and after burnout.
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const double P = propellant_per_stage_kg[i];
    const double F = flow_per_stage_kgps[i];  // d P / dt = −F
    const Eigen::Matrix3d* jp = &stages_[i].j;
    Eigen::Matrix3d jl;
    if (listing) {
      jl = stages_[i].jA + fsmot_per_stage[i] * stages_[i].jB;
      jp = &jl;
    }
    const Eigen::Matrix3d& j = *jp;
    if (P != 0.0) {
      m += P;                                 // (2.5,1)
      S += P * stages_[i].s;                  // numerators of (2.5,3)
      J += P * j;
    }
    if (F != 0.0) {
      m_dot -= F;                             // (2.5,5)
      S_dot -= F * stages_[i].s;
      J_dot -= F * j;
      if (listing) S_dot_listing -= F * (stages_[i].sA + fsmot_per_stage[i] * stages_[i].sB);
    }
  }
  if (!(m > 0.0)) throw OutOfModelRange("mass properties: total mass " + message_number(m) + " kg is not positive");

  const Eigen::Vector3d c = S / m;                    // (2.5,3)
  const Eigen::Matrix3d Id = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Q = S.squaredNorm() * Id - S * S.transpose();  // m²(|c|²1 − ccᵀ)
  out.mass_kg = m;
  out.cg_R = R_to_B(c);  // L_RB is its own inverse
  out.inertia_B = J - Q / m;                                  // (2.5,2a–f), parallel axis
  if (!flowing) {
    // Nothing burns: m_dot, S_dot, J_dot are +0, and the formulas below give exactly +0 in
    // every rate (each is +0 − (±0) or +0 + (±0)); set them directly.
    out.mass_dot_kgps = 0.0;
    out.cg_dot_R = R_to_B(Eigen::Vector3d::Zero());
    out.inertia_dot_B.setZero();
    return;
  }
  const Eigen::Vector3d c_dot = (S_dot - m_dot * c) / m;  // (2.5,7)
  // The inertia rates of the listing (XIDX … XIDYZ, statements 330–331) use its SWDX, SWDY,
  // SWDZ; the cg rate keeps the exact first-moment rate (the listing has none).
  const Eigen::Vector3d& Sd = listing ? S_dot_listing : S_dot;
  const Eigen::Matrix3d Q_dot = 2.0 * S.dot(Sd) * Id - Sd * S.transpose() - S * Sd.transpose();
  out.mass_dot_kgps = m_dot;
  out.cg_dot_R = R_to_B(c_dot);
  out.inertia_dot_B = J_dot - Q_dot / m + (m_dot / (m * m)) * Q;  // (2.5,6) generalised
}

double MassModel::asymmetry(std::span<const double> propellant_per_stage_kg) const {
  Zeros flow(stages_.size());
  MassProperties mp;
  evaluate(propellant_per_stage_kg, flow.span(), mp);
  const Eigen::Matrix3d& I = mp.inertia_B;
  const double ref = std::max(I(1, 1), I(2, 2));
  if (!(ref > 0.0)) return 0.0;  // a point mass (or massless transverse inertia): nothing to test
  const double gyration = std::sqrt(ref / mp.mass_kg);
  return std::max({std::abs(I(0, 1)) / ref, std::abs(I(0, 2)) / ref, std::abs(I(1, 2)) / ref,
                   std::abs(I(1, 1) - I(2, 2)) / ref,
                   std::hypot(mp.cg_R.y(), mp.cg_R.z()) / gyration});
}

bool MassModel::is_axisymmetric(double rel_tol) const {
  Zeros work(loaded_.size());
  const std::span<double> prop = work.span();
  std::copy(loaded_.begin(), loaded_.end(), prop.begin());
  if (!(asymmetry(prop) <= rel_tol)) return false;  // full
  for (std::size_t i = 0; i < prop.size(); ++i)
    if (std::isfinite(ignition_[i])) prop[i] = 0.0;  // end state: failed stages stay full
  return asymmetry(prop) <= rel_tol;
}

std::size_t MassModel::staging_sequence(std::vector<double>& seq, std::vector<std::size_t>& order) const {
  const std::size_t n = stages_.size();
  order.clear();
  order.reserve(n);        // the most there can be (every stage ignites): no growth later
  seq.reserve(n * (n + 1));
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(ignition_[i])) order.push_back(i);
  // Stable insertion sort by ignition time (a handful of stages; std::stable_sort may allocate).
  for (std::size_t a = 1; a < order.size(); ++a)
    for (std::size_t b = a; b > 0 && ignition_[order[b]] < ignition_[order[b - 1]]; --b) std::swap(order[b], order[b - 1]);
  seq.assign(loaded_.begin(), loaded_.end());
  std::size_t configurations = 1;
  for (std::size_t k = 0; k < order.size(); ++configurations) {
    seq.resize(seq.size() + n);  // a copy of the previous configuration, then this group burnt out
    std::copy_n(seq.begin() + static_cast<std::ptrdiff_t>((configurations - 1) * n), n,
                seq.begin() + static_cast<std::ptrdiff_t>(configurations * n));
    double* prop = seq.data() + configurations * n;
    const double t_ig = ignition_[order[k]];
    for (; k < order.size() && ignition_[order[k]] == t_ig; ++k) prop[order[k]] = 0.0;
  }
  return configurations;
}

double MassModel::max_staging_asymmetry() const {
  std::vector<double> seq;
  std::vector<std::size_t> order;
  const std::size_t configurations = staging_sequence(seq, order), n = stages_.size();
  double worst = asymmetry(std::span<const double>(seq.data(), n));
  for (std::size_t k = 1; k < configurations; ++k)
    worst = std::max(worst, asymmetry(std::span<const double>(seq.data() + k * n, n)));
  return worst;
}

}  // namespace balsim
