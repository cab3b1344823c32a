// balsim — one pass of the 1983 main loop (include/balsim/legacy/legacy_pass.hpp).
#include "balsim/legacy/legacy_pass.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace balsim {

namespace {

/// Bitwise equality of the first n entries (+0 and −0 differ; a NaN equals itself).
bool same_bits(const std::array<double, kMaxStages>& a, const std::array<double, kMaxStages>& b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)  // memcmp's test, inline (a library call per array cost more than the test)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

}  // namespace

FrozenBlock legacy_block(const SixDof& sys, double t, ConstVec y, double t_branch) {
  FrozenBlock b;  // weighed = false: the mass properties are computed
  legacy_block(sys, t, y, t_branch, b);
  return b;
}

void legacy_block(const SixDof& sys, double t, ConstVec y, double t_branch, FrozenBlock& b) {
  // Statements 300–331: WTSD, THR, LOMO, CDRAG for every stage at TIME, then WGHT, XCGT, XIX…
  // and XIDX… from WTS (the propellant of this pass's state) and WTSD.
  const StateLayout& S = sys.layout();
  const Propulsion& prop = sys.propulsion();
  const Vehicle& v = sys.vehicle();
  const std::size_t ns = S.n_stages;
  const double tb = std::isnan(t_branch) ? t : t_branch;
  b.t = t;
  // WGHT = WGHT + WTS(I) (seed 1560): with the listing switch a negative WTS is weighed as it is.
  const bool negative = v.listing.negative_propellant;
  std::array<double, kMaxStages> mp{}, flow{};
  for (std::size_t i = 0; i < ns; ++i) mp[i] = negative ? y[S.m_prop + i] : std::max(0.0, y[S.m_prop + i]);
  bool burning = false;  // any stage's table read on this branch (Propulsion::stage_at().burning)
  for (std::size_t i = 0; i < ns; ++i) {
    const StageState st = prop.stage_at(i, tb, t);
    flow[i] = st.flow_kgps;
    burning = burning || st.burning;
  }
  std::array<double, kMaxStages> fsmot{};  // listing switch multi_motor_simplifications
  const std::size_t nf = v.listing.multi_motor_simplifications ? ns : 0;
  // FSMOT is carried from the previous block pass (b.fsmot_left), not found from TIME.
  if (nf != 0) b.fsmot_left = prop.listing_fsmot_pass(t, b.fsmot_left, std::span<double>(fsmot.data(), nf));
  const bool same = b.weighed && same_bits(mp, b.weighed_propellant_kg, ns) &&
                    same_bits(flow, b.weighed_flow_kgps, ns) && same_bits(fsmot, b.weighed_fsmot, nf);
  b.weighed_propellant_kg = mp;
  b.weighed_flow_kgps = flow;
  b.weighed_fsmot = fsmot;
  b.flow_kgps = flow;
  if (!same) {
    b.weighed = false;  // until evaluate() returns (it may throw)
    sys.mass_model().evaluate(std::span<const double>(mp.data(), ns), std::span<const double>(flow.data(), ns), b.mass,
                              std::span<const double>(fsmot.data(), nf));
    b.weighed = true;
  }
  // With no stage burning (the same table_thrust test as stage_at's), Propulsion::evaluate gives
  // ThrustOutput{} and leaves every flow at +0 — the values already here: the coast skips it.
  b.thrust = ThrustOutput{};
  if (burning) prop.evaluate(tb, t, b.mass.cg_R, b.thrust, std::span<double>(b.flow_kgps.data(), ns));
  b.on = {};
  b.motor_on = false;
  b.plume_drag = 1.0;
  for (std::size_t i = 0; i < ns; ++i) {
    // 302/304: IF(TIME−TIG) <0 off; IF(TIME−TIG−TTHRT(L)·CTHRT) ≤ 0 on — both ends inclusive.
    const double tig = prop.ignition_time(i), tbo = prop.burnout_time(i);
    b.on[i] = !v.stages[i].failed && tb >= tig && tb <= tbo;
    if (!b.on[i]) continue;
    b.motor_on = true;                        // LOMO = 1
    b.plume_drag = v.stages[i].plume_drag;    // CDRAG = TCCD(I): the last one wins
  }
}

void evaluate_pass(const SixDof& sys, double t, ConstVec y, const Branch& branch, FlightPoint& fp,
                   Vec ydot, const LegacyPass& pass) {
  if (pass.block == nullptr) throw std::invalid_argument("evaluate_pass: LegacyPass without a block");
  SuppliedTerms terms;
  // GOTO (390,300,390,300), KUTTA: the block's values of the last block pass are reused.
  terms.mass = &pass.block->mass;
  terms.thrust = &pass.block->thrust;
  terms.flow_kgps = &pass.block->flow_kgps;
  // CDRAG = 1.0 on every pass (seed ~1399), = TCCD only inside the block; TCCL, TCCP unused.
  terms.plume_drag = pass.block_pass ? pass.block->plume_drag : 1.0;
  terms.plume_normal = 1.0;
  terms.plume_cp = 1.0;
  // 913: IPASS = 0 on the very first pass → α = β = 0 (ALFIN keeps its static 0); 912: ATAN.
  terms.angles = pass.first_pass ? AngleRule::Zero : AngleRule::ListingAtan;
  // Statement 402 (NOROL = 1): forces in F_B', QD = (TM − Q·XIDY)/XIY, RD = (TN − R·XIDY)/XIY.
  terms.printed_nonrolling = true;
  terms.outputs = pass.outputs;
  sys.evaluate(t, y, branch, fp, ydot, terms);
}

}  // namespace balsim
