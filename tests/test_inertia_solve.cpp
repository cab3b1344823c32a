// inverse_times(I, b) (include/balsim/dynamics/inertia_solve.hpp) against the form it replaces in
// the general formulation's ω̇ (2.3,15)/(2.3,17), Eigen's I.inverse() * b: the same bits (== on
// every component, NaN where Eigen gives NaN) — over random matrices, ill-conditioned and
// singular ones, IEEE specials, and the inertia tensors of robot9 (products of inertia from its
// cg offset) at every coast configuration and mid-burn. And, independently of Eigen, that the
// result solves I ω̇ = b to round-off for well-conditioned inertia tensors.
#define BOOST_TEST_MODULE inertia_solve
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "balsim/dynamics/inertia_solve.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/physics/mass_properties.hpp"
#include "balsim/physics/propulsion.hpp"

using namespace balsim;

namespace {

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// True when inverse_times(m, b) has the bits of m.inverse() * b (signs of zero included).
bool same_as_eigen(const Mat3& m, const Vec3& b) {
  const Vec3 e = m.inverse() * b, a = inverse_times(m, b);
  for (int i = 0; i < 3; ++i)
    if (!same(e[i], a[i]) || std::signbit(e[i]) != std::signbit(a[i])) return false;
  return true;
}

}  // namespace

BOOST_AUTO_TEST_CASE(random_and_ill_conditioned_matrices_give_eigens_bits) {
  std::mt19937_64 gen(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-30.0, 30.0);
  int mismatches = 0;
  for (int k = 0; k < 200000; ++k) {
    Mat3 m;
    for (int i = 0; i < 9; ++i) m.data()[i] = u(gen) * std::pow(10.0, k % 4 == 0 ? e(gen) : 0.0);
    if (k % 7 == 0) m.row(2) = m.row(0) + 1e-12 * m.row(1);  // nearly singular
    if (k % 11 == 0) m = (m * m.transpose()).eval();        // symmetric, as an inertia tensor
    const Vec3 b(u(gen), u(gen), u(gen));
    mismatches += same_as_eigen(m, b) ? 0 : 1;
  }
  BOOST_TEST(mismatches == 0);
}

BOOST_AUTO_TEST_CASE(singular_and_special_matrices_give_eigens_bits) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3 b(1.0, -2.0, 0.5);
  BOOST_TEST(same_as_eigen(Mat3::Zero(), b));                                // det 0: inf/NaN entries
  Mat3 rank1 = Vec3(1.0, 2.0, 3.0) * Vec3(4.0, 5.0, 6.0).transpose();
  BOOST_TEST(same_as_eigen(rank1, b));
  BOOST_TEST(same_as_eigen(Mat3::Identity(), Vec3(-0.0, 0.0, -0.0)));      // signs of zero
  Mat3 m = Mat3::Identity();
  for (double s : {inf, -inf, nan, 1e308, 1e-308, 5e-324}) {
    for (int i = 0; i < 9; ++i) {
      Mat3 x = m;
      x.data()[i] = s;
      BOOST_TEST(same_as_eigen(x, b), "entry " << i << " = " << s);
    }
  }
}

BOOST_AUTO_TEST_CASE(robot9_inertia_tensors_give_eigens_bits_and_solve_the_system) {
  // robot9 has a 3 mm lateral cg offset, so its inertia about the cg has products of inertia
  // (all nine entries in play). Every coast configuration (full, then each stage empty in turn)
  // and each stage half burnt, with rate-equation right-hand sides over ±1e4 N·m.
  const Vehicle v = load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/robot9.yaml");
  const MassModel mm(v);
  const Propulsion prop(v);
  const std::size_t n = mm.stage_count();
  std::vector<double> P(n), flow(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) P[i] = prop.loaded_propellant(i);
  std::vector<std::vector<double>> configs{P};
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> half = configs.back();
    half[k] *= 0.5;
    configs.push_back(half);
    std::vector<double> empty = configs.back();
    empty[k] = 0.0;
    configs.push_back(empty);
  }
  std::mt19937_64 gen(13);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  int mismatches = 0;
  double worst_residual = 0.0;
  bool off_diagonal = false;
  for (const auto& c : configs) {
    MassProperties mp;
    mm.evaluate(c, flow, mp);
    const Mat3& I = mp.inertia_B;
    off_diagonal = off_diagonal || I(0, 1) != 0.0 || I(0, 2) != 0.0 || I(1, 2) != 0.0;
    for (int k = 0; k < 2000; ++k) {
      const Vec3 b(u(gen), u(gen), u(gen));
      mismatches += same_as_eigen(I, b) ? 0 : 1;
      const Vec3 w = inverse_times(I, b);
      worst_residual = std::max(worst_residual, (I * w - b).norm() / b.norm());
    }
  }
  BOOST_TEST(off_diagonal);  // the test exercises the products of inertia
  BOOST_TEST(mismatches == 0);
  // Backward error of a cofactor solve: a few units of 2⁻⁵³ times the condition number, which
  // is I_yy/I_xx ≈ 35 for robot9: 1e-13 leaves a factor ≈ 25 of margin.
  BOOST_TEST(worst_residual < 1e-13);
}
