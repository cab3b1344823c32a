// SixDof::rhs() builds its FlightPoint with no_init (include/balsim/physics/no_init.hpp): the
// Eigen members of the point and of the models' results are not zeroed. That is sound only if
// rhs() writes each member before reading it. Test: before every call the stack below the caller
// is filled with all-ones bytes (a NaN as a double), so a member read before it is written would
// carry a NaN into the derivative; the derivative must equal, bit for bit, the one evaluate()
// computes from a zeroed point — for the shipped vehicles, in burn and coast, in every launch
// mode, over random states. (Checked: with rhs() made to read the unwritten fp.accel_I, this test
// fails — the NaN reaches the derivative and the finiteness guard throws.)
#define BOOST_TEST_MODULE rhs_point
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "balsim/dynamics/six_dof.hpp"
#include "balsim/io/vehicle_loader.hpp"

using namespace balsim;

namespace {

/// Leaves 32 KiB of the stack below the caller filled with 0xFF bytes (NaN doubles).
[[gnu::noinline]] void poison_stack() {
  volatile unsigned char area[32768];
  for (auto& c : area) c = 0xFF;  // volatile: the stores are not optimised away
}

[[gnu::noinline]] void poisoned_rhs(const SixDof& sys, double t, const std::vector<double>& y, std::vector<double>& yd,
                                    const Branch& b) {
  poison_stack();
  sys.rhs(t, y, yd, b);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

BOOST_AUTO_TEST_CASE(rhs_is_evaluate_bit_for_bit_whatever_the_stack_holds) {
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0), frac(0.0, 1.0);
  int compared = 0, mismatches = 0;
  for (const char* name : {"robot9", "mk66", "crv7_bats"}) {
    const Vehicle v = load_vehicle(std::string(BALSIM_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
    const SixDof sys(v);
    const StateLayout& S = sys.layout();
    const std::vector<double> y0 = sys.initial_state();
    for (int k = 0; k < 400; ++k) {
      std::vector<double> y = y0;
      for (int i = 0; i < 3; ++i) {
        y[S.r_I + i] += 500.0 * u(gen) - (i == 2 ? 3000.0 * frac(gen) : 0.0);  // up to 3 km up
        y[S.v_B + i] += (i == 0 ? 300.0 : 20.0) * (i == 0 ? frac(gen) : u(gen));
        y[S.w_B + i] += (i == 0 ? 60.0 : 1.0) * u(gen);
      }
      if (S.attitude == AttitudeRep::Quaternion)
        for (int i = 0; i < 4; ++i) y[S.att + i] += 0.2 * u(gen);  // not unit: the DCM divides by |q|²
      for (std::size_t i = 0; i < S.n_stages; ++i)
        y[S.m_prop + i] = k % 3 == 0 ? 0.0 : y0[S.m_prop + i] * frac(gen);  // burnt out, or part burnt
      const double t = 20.0 * frac(gen) * frac(gen);                            // burns and coasts
      Branch b;
      b.mode = static_cast<int>(k % 5 == 0 ? LaunchMode::Sliding : k % 7 == 0 ? LaunchMode::Held : LaunchMode::Free);
      std::vector<double> fast(y.size()), ref(y.size());
      poisoned_rhs(sys, t, y, fast, b);
      FlightPoint fp;  // zeroed
      sys.evaluate(t, y, b, fp, ref);
      for (std::size_t i = 0; i < y.size(); ++i) mismatches += same_bits(fast[i], ref[i]) ? 0 : 1;
      ++compared;
    }
  }
  BOOST_TEST(compared == 1200);
  BOOST_TEST(mismatches == 0);
}
