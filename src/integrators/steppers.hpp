// balsim — private: the factories of the three steppers (stepper.hpp), for integrate() and for
// IntegratorSession (balsim/integrators/session.hpp), which keeps one of them across runs.
#pragma once

#include <memory>

#include "balsim/integrators/settings.hpp"
#include "stepper.hpp"

namespace balsim::detail {

/// Each validates its settings (InputError) and returns a stepper that has created nothing
/// yet; its first start() creates the SUNDIALS objects, later start()s of a problem of the same
/// size and event count re-initialise them.
std::unique_ptr<Stepper> make_cvode_stepper(const CvodeSettings& s);
std::unique_ptr<Stepper> make_erk_stepper(const ErkSettings& s);
std::unique_ptr<Stepper> make_rk4_stepper(const Rk4Settings& s);

}  // namespace balsim::detail
