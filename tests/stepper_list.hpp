// balsim tests — the steppers a typed test runs over (BOOST_AUTO_TEST_CASE_TEMPLATE): CVODE
// Adams, CVODE BDF, ARKODE ERK and aligned RK4, each with one tolerance / step chosen by the
// test file (`Tol`: a struct with `static constexpr double tol` for rtol = atol of the adaptive
// methods and `static constexpr double rk4_dt` for both RK4 steps [s]).
#pragma once

#include <boost/mpl/list.hpp>

#include "balsim/integrators/integrator.hpp"

namespace balsim::testing {

template <class Tol>
IntegratorSettings stepper_settings(IntegratorKind k, CvodeSettings::Method m = CvodeSettings::Method::Adams) {
  IntegratorSettings s;
  s.kind = k;
  s.cvode.rtol = s.erk.rtol = Tol::tol;
  s.cvode.atol = s.erk.atol = Tol::tol;
  s.cvode.method = m;
  s.rk4 = {Tol::rk4_dt, Tol::rk4_dt, true};
  return s;
}
template <class Tol> struct CvodeAdams {
  static IntegratorSettings settings() { return stepper_settings<Tol>(IntegratorKind::Cvode); }
};
template <class Tol> struct CvodeBdf {
  static IntegratorSettings settings() {
    return stepper_settings<Tol>(IntegratorKind::Cvode, CvodeSettings::Method::Bdf);
  }
};
template <class Tol> struct Erk {
  static IntegratorSettings settings() { return stepper_settings<Tol>(IntegratorKind::Erk); }
};
template <class Tol> struct Rk4Aligned {
  static IntegratorSettings settings() { return stepper_settings<Tol>(IntegratorKind::Rk4); }
};
template <class Tol>
using Steppers = boost::mpl::list<CvodeAdams<Tol>, CvodeBdf<Tol>, Erk<Tol>, Rk4Aligned<Tol>>;

}  // namespace balsim::testing
