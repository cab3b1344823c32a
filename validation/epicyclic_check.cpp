// epicyclic_check — the linear (epicyclic) pitch–yaw theory of a spinning finned projectile
// against balsim's nonlinear 6-DOF flight.
//
//   epicyclic_check --vehicle FILE --out DIR [--quiet]
//
// Linear theory (McCoy, Modern Exterior Ballistics, ch. 10, time form), derived here from
// balsim's own model (aerodynamics.hpp, six_dof.hpp) for an axisymmetric body (I_yy = I_zz = I,
// I_xx), constant speed V, density ρ, spin p, no gravity, no drag, no Magnus:
//   body axes, α ≈ w/V, β ≈ v/V, ξ = β + iα, η = r − iq:
//     ξ' = −(k + ip) ξ − η,     η' = A ξ + (D + iJp) η,   J = I_xx/I − 1,
//     k = ρ S V C_Nα/(2m)            (normal force: the lift, C_D = 0)
//     D = C_mq ρ V S b²/(4I)          (pitch damping, (2.4,13b): ¼ρVSb² C_mq q)
//     A = l C_Nα ½ρV² S / I           (static moment, l = x_cp − x_cg > 0: cp behind the cg)
//   in the non-rolling frame ζ = ξ e^{ipt} this is exactly McCoy's equation
//     ζ'' + (H − iP) ζ' − (M + iPT) ζ = 0,
//     P = I_xx p / I,  H = k − D,  T = k,  M = −A + D k   (McCoy drops the product D k)
//   with ζ = K_f e^{λ_f t} + K_s e^{λ_s t}, λ = −δ + iω the roots of
//     λ² + (H − iP) λ − (M + iPT) = 0,
//   and for ζ(0) = 0, ζ'(0) = i q0 (the flight starts with α = β = 0 and a pitch rate q0):
//     K_f = −K_s = i q0 / (λ_f − λ_s).
// The simulated α, β history (every 2 ms) is rotated to the non-rolling frame and fitted
// with two damped complex exponentials by Prony's method (the exact recurrence
// ζ_{n+2} = c1 ζ_{n+1} + c0 ζ_n of such a signal, least squares; z² − c1 z − c0 = 0,
// λ = ln z / Δt). Damping rates δ and frequencies ω of both modes are compared with the
// roots, and ζ(t) with the closed form, for the file's q0 and for 2 q0.
// Tolerance: the model differs from its linearisation by terms of relative size α² (atan2
// vs w/u, the cos α in u = V cos α, the normal force's component along the path, which
// changes V by ~k α² t ≤ α²/2 over the decay): |λ_fit − λ_theory| ≤ α_max² |λ_theory|, α_max
// the largest total angle of attack of the run [rad] (the terms are α²/3, α²/2 and ≤ α²/2 at
// the start, and α decays: their sum stays below α_max²); the same bound for ζ(t) against
// the closed form. The 2 q0 run must show the error growing (it is the linearisation error,
// not the fit's or the integrator's). McCoy's M (without D k) is off by D k/A ≈ 1 % here:
// reported, not tested. Exit 0 pass, 1 fail, 2 error.
#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "balsim/physics/atmosphere.hpp"
#include "balsim/sim/simulation.hpp"
#include "check_report.hpp"

namespace fs = std::filesystem;
using namespace balsim;
using cd = std::complex<double>;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Theory {
  double k, D, A, P, H, T, M, M_mccoy, l, rho, V, p;
  cd lf, ls;            // fast, slow roots (exact linearisation)
  cd lf_mc, ls_mc;      // McCoy's coefficients (M without D k)
};

std::pair<cd, cd> roots(double H, double P, double M, double T) {
  // λ² + (H − iP) λ − (M + iPT) = 0
  const cd b(H, -P), c(-M, -P * T);
  const cd s = std::sqrt(b * b - 4.0 * c);
  cd r1 = (-b + s) / 2.0, r2 = (-b - s) / 2.0;
  if (std::abs(r1.imag()) < std::abs(r2.imag())) std::swap(r1, r2);  // fast = larger |ω|
  return {r1, r2};
}

Theory theory(const Vehicle& v) {
  Theory th;
  const auto& a = v.aero;
  const Atmosphere atm(v.atmosphere);
  th.rho = atm.at(v.launch.altitude_m).density_kgpm3;
  th.V = v.launch.u0_mps;
  th.p = v.launch.p0_radps;
  const double m = v.airframe.mass_kg + v.payload.mass_kg;
  const double I = v.airframe.iyy_kgm2, Ix = v.airframe.ixx_kgm2;
  const double S = a.ref_area_m2, b = a.ref_diameter_m;
  const double cna = a.cn_alpha.front() * a.fxcn;
  th.l = a.xcp_m.front() + a.dxcp_m - v.airframe.cg.x_m;
  th.k = th.rho * S * th.V * cna / (2.0 * m);
  th.D = a.cmq * th.rho * th.V * S * b * b / (4.0 * I);
  th.A = th.l * cna * 0.5 * th.rho * th.V * th.V * S / I;
  th.P = Ix * th.p / I;
  th.H = th.k - th.D;
  th.T = th.k;
  th.M = -th.A + th.D * th.k;
  th.M_mccoy = -th.A;
  std::tie(th.lf, th.ls) = roots(th.H, th.P, th.M, th.T);
  std::tie(th.lf_mc, th.ls_mc) = roots(th.H, th.P, th.M_mccoy, th.T);
  return th;
}

void require_theory_conditions(const Vehicle& v) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::runtime_error("the vehicle breaks a condition of the linear theory: " + what);
  };
  const auto& a = v.aero;
  need(v.stages.empty(), "no motors (constant mass, no thrust)");
  need(v.airframe.iyy_kgm2 == v.airframe.izz_kgm2, "I_yy = I_zz");
  need(std::all_of(a.cd.begin(), a.cd.end(), [](double x) { return x == 0.0; }), "C_D = 0 (constant speed)");
  need(std::adjacent_find(a.cn_alpha.begin(), a.cn_alpha.end(), std::not_equal_to<>()) == a.cn_alpha.end(),
       "constant C_N_alpha");
  need(std::adjacent_find(a.xcp_m.begin(), a.xcp_m.end(), std::not_equal_to<>()) == a.xcp_m.end(), "constant x_cp");
  need(a.cn_beta.empty() || a.cn_beta == a.cn_alpha, "C_N_beta = C_N_alpha");
  need(a.cnr == a.cmq, "C_nr = C_mq");
  need(a.clp == 0.0 && a.fin_cant_rad == 0.0 && a.pf_cl_alpha == 0.0, "no roll moment (constant p)");
  need(v.gravity.g0_mps2 <= 1e-6, "no gravity (g0 <= 1e-6 m/s^2)");
  need(v.wind.alt_m.empty(), "still air");
  need(v.launch.v0_mps == 0.0 && v.launch.w0_mps == 0.0 && v.launch.r0_radps == 0.0 &&
           v.launch.theta0_rad == 0.0 && v.launch.rail_length_m == 0.0,
       "start: alpha = beta = 0, r = 0, horizontal, free flight");
}

struct Fit {
  cd lf, ls, Kf, Ks;
  double alpha_max = 0;       // largest total angle of attack [rad]
  double zeta_rel_err = 0;    // max |ζ_sim − ζ_closed form| / max |ζ|
  double p_drift = 0;         // max |p − p0| / p0
  double speed_drift = 0;     // max |V − V0| / V0
  std::vector<double> t, beta_nr, alpha_nr, beta_th, alpha_th;  // non-rolling frame [deg]
};

Fit fly_and_fit(const Vehicle& v, const Theory& th) {
  const SixDof sys(v);
  RunOptions opt;
  opt.cvode.rtol = 1e-11;  // integration error far below the α² linearisation error (~1e-5)
  opt.cvode.atol = 1e-11;
  const FlightResult res = simulate(sys, opt);
  if (res.summary.status != "time_limit") throw std::runtime_error("flight ended early: " + res.summary.status);
  const auto& tc = trajectory_columns();
  auto ci = [&](const std::string& n) {
    for (std::size_t i = 0; i < tc.size(); ++i)
      if (tc[i].name == n) return i;
    throw std::runtime_error("no column " + n);
  };
  const std::size_t it = ci("t"), ia = ci("alpha"), ib = ci("beta"), ip = ci("p"), iv = ci("airspeed");
  const double dt = v.sim.sample_dt_s;
  Fit f;
  std::vector<cd> z;
  const double q0 = v.launch.q0_radps;
  const cd Kf = cd(0.0, q0) / (th.lf - th.ls);
  double zmax = 0, emax = 0;
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const auto& r = res.rows[i];
    const double t = r[it];
    const long n = std::lround(t / dt);
    if (std::abs(t - dt * static_cast<double>(n)) > 1e-9 || static_cast<std::size_t>(n) != z.size()) continue;
    const double a = r[ia] / kDeg, b = r[ib] / kDeg;
    const cd xi(b, a);
    const cd zeta = xi * std::exp(cd(0.0, th.p * t));  // body frame → non-rolling frame
    z.push_back(zeta);
    const cd zth = Kf * (std::exp(th.lf * t) - std::exp(th.ls * t));
    zmax = std::max(zmax, std::abs(zth));
    emax = std::max(emax, std::abs(zeta - zth));
    f.alpha_max = std::max(f.alpha_max, std::hypot(a, b));
    f.p_drift = std::max(f.p_drift, std::abs(r[ip] / kDeg - th.p) / th.p);
    f.speed_drift = std::max(f.speed_drift, std::abs(r[iv] - th.V) / th.V);
    f.t.push_back(t);
    f.beta_nr.push_back(zeta.real() * kDeg);
    f.alpha_nr.push_back(zeta.imag() * kDeg);
    f.beta_th.push_back(zth.real() * kDeg);
    f.alpha_th.push_back(zth.imag() * kDeg);
  }
  if (z.size() < 50) throw std::runtime_error("too few samples for the fit");
  f.zeta_rel_err = emax / zmax;
  // Prony: ζ_{n+2} = c1 ζ_{n+1} + c0 ζ_n.
  const std::size_t N = z.size() - 2;
  Eigen::MatrixXcd Am(N, 2);
  Eigen::VectorXcd bv(N);
  for (std::size_t n = 0; n < N; ++n) {
    Am(n, 0) = z[n + 1];
    Am(n, 1) = z[n];
    bv(n) = z[n + 2];
  }
  const Eigen::VectorXcd c = Am.colPivHouseholderQr().solve(bv);
  const cd s = std::sqrt(c(0) * c(0) + 4.0 * c(1));
  const cd z1 = (c(0) + s) / 2.0, z2 = (c(0) - s) / 2.0;
  cd l1 = std::log(z1) / dt, l2 = std::log(z2) / dt;
  if (std::abs(l1 - th.lf) + std::abs(l2 - th.ls) > std::abs(l2 - th.lf) + std::abs(l1 - th.ls)) std::swap(l1, l2);
  f.lf = l1;
  f.ls = l2;
  // Amplitudes by least squares with the fitted exponents.
  Eigen::MatrixXcd E(z.size(), 2);
  Eigen::VectorXcd zz(z.size());
  for (std::size_t n = 0; n < z.size(); ++n) {
    const double t = dt * static_cast<double>(n);
    E(n, 0) = std::exp(l1 * t);
    E(n, 1) = std::exp(l2 * t);
    zz(n) = z[n];
  }
  const Eigen::VectorXcd K = E.colPivHouseholderQr().solve(zz);
  f.Kf = K(0);
  f.Ks = K(1);
  return f;
}

std::string g(double x, int p = 6) { return balsim::validation::sig(x, p); }

int run(const fs::path& file, const fs::path& out, bool quiet) {
  const Vehicle v0 = load_vehicle_yaml(file.string());
  require_theory_conditions(v0);
  const Theory th = theory(v0);
  if (!(th.A > 0)) throw std::runtime_error("not statically stable (x_cp must lie behind the cg)");

  struct Run { double scale; Fit fit; double err_f, err_s, tol; bool pass; };
  std::vector<Run> runs;
  for (double scale : {1.0, 2.0}) {
    Vehicle v = v0;
    v.launch.q0_radps *= scale;
    Run r{scale, fly_and_fit(v, th), 0, 0, 0, false};
    r.err_f = std::abs(r.fit.lf - th.lf) / std::abs(th.lf);
    r.err_s = std::abs(r.fit.ls - th.ls) / std::abs(th.ls);
    r.tol = r.fit.alpha_max * r.fit.alpha_max;  // linearisation error, see the header
    r.pass = r.err_f <= r.tol && r.err_s <= r.tol && r.fit.zeta_rel_err <= r.tol;
    runs.push_back(r);
  }
  // The residual is the linearisation error: doubling the disturbance must increase it.
  const double e1 = std::max(runs[0].err_f, runs[0].err_s), e2 = std::max(runs[1].err_f, runs[1].err_s);
  const bool grows = e2 > e1;
  bool all = grows;
  for (const auto& r : runs) all = all && r.pass;

  std::ostringstream md;
  md << "### Epicyclic pitch–yaw theory (`" << file.filename().string() << "`)\n\n"
     << "V = " << g(th.V) << " m/s, ρ = " << g(th.rho) << " kg/m³, p = " << g(th.p) << " rad/s ("
     << g(th.p / (2 * std::numbers::pi)) << " rev/s), static margin l = " << g(th.l) << " m.\n"
     << "Coefficients (time form, 1/s and 1/s²): k = T = " << g(th.k) << ", D = " << g(th.D) << ", A = " << g(th.A)
     << ", P = " << g(th.P) << ", H = " << g(th.H) << ", M = " << g(th.M) << " (McCoy, without D k: "
     << g(th.M_mccoy) << ").\n\n"
     << "| run | mode | theory δ [1/s] | theory ω [rad/s] | McCoy δ, ω | balsim fit δ | balsim fit ω | "
        "\\|λ_fit − λ\\|/\\|λ\\| | tolerance α_max² | |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const std::string name = "q0 × " + g(r.scale, 2) + " (α_max " + g(r.fit.alpha_max * kDeg, 3) + "°)";
    const cd lt[2] = {th.lf, th.ls}, lm[2] = {th.lf_mc, th.ls_mc}, lfit[2] = {r.fit.lf, r.fit.ls};
    const double err[2] = {r.err_f, r.err_s};
    for (int i = 0; i < 2; ++i)
      md << "| " << name << " | " << (i == 0 ? "fast" : "slow") << " | " << g(-lt[i].real(), 7) << " | "
         << g(lt[i].imag(), 7) << " | " << g(-lm[i].real(), 5) << ", " << g(lm[i].imag(), 6) << " | "
         << g(-lfit[i].real(), 7) << " | " << g(lfit[i].imag(), 7) << " | " << g(err[i], 2) << " | "
         << g(r.tol, 2) << " | " << (err[i] <= r.tol ? "ok" : "**FAIL**") << " |\n";
  }
  md << "\nClosed-form ζ(t) (theory roots, K_f = −K_s = i q0/(λ_f − λ_s)) against the simulated ζ: max "
        "|ζ_sim − ζ_th| / max |ζ_th| = "
     << g(runs[0].fit.zeta_rel_err, 2) << " (q0), " << g(runs[1].fit.zeta_rel_err, 2)
     << " (2 q0). Largest relative change of the spin p: " << g(runs[0].fit.p_drift, 2)
     << "; of the airspeed: " << g(runs[0].fit.speed_drift, 2) << " (q0), " << g(runs[1].fit.speed_drift, 2)
     << " (2 q0). Fit error grows with the disturbance (" << g(e1, 2) << " → " << g(e2, 2) << "): "
     << (grows ? "yes, it is the linearisation error" : "**NO**") << ".\n\n";

  nlohmann::json j;
  j["pass"] = all;
  j["theory"] = {{"k", th.k}, {"D", th.D}, {"A", th.A}, {"P", th.P}, {"H", th.H}, {"M", th.M},
                 {"fast", {-th.lf.real(), th.lf.imag()}}, {"slow", {-th.ls.real(), th.ls.imag()}}};
  for (const auto& r : runs) {
    nlohmann::json x;
    x["scale"] = r.scale;
    x["fast"] = {-r.fit.lf.real(), r.fit.lf.imag()};
    x["slow"] = {-r.fit.ls.real(), r.fit.ls.imag()};
    x["err_fast"] = r.err_f;
    x["err_slow"] = r.err_s;
    x["tolerance"] = r.tol;
    x["alpha_max_deg"] = r.fit.alpha_max * kDeg;
    x["zeta_rel_err"] = r.fit.zeta_rel_err;
    x["t"] = r.fit.t;
    x["beta_nr_deg"] = r.fit.beta_nr;
    x["alpha_nr_deg"] = r.fit.alpha_nr;
    x["beta_theory_deg"] = r.fit.beta_th;
    x["alpha_theory_deg"] = r.fit.alpha_th;
    j["runs"].push_back(x);
  }
  return balsim::validation::write_check_report(out, "epicyclic", md.str(), j, all, quiet, "epicyclic");
}

}  // namespace

int main(int argc, char** argv) { return balsim::validation::vehicle_check_main(argc, argv, "epicyclic_check", run); }
