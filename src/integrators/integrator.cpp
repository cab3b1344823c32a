#include "balsim/integrators/integrator.hpp"

#include <stdexcept>

#include "balsim/integrators/session.hpp"
#include "event_driver.hpp"
#include "integration_common.hpp"
#include "steppers.hpp"

#include "balsim/integrators/cvode_integrator.hpp"
#include "balsim/integrators/erk_integrator.hpp"
#include "balsim/integrators/rk4_integrator.hpp"

namespace balsim {

namespace {
constexpr IntegratorInfo kIntegrators[] = {
    {IntegratorKind::Cvode, "cvode", true, true},
    {IntegratorKind::Erk, "erk", true, true},
    {IntegratorKind::Rk4, "rk4", false, true},
    {IntegratorKind::Legacy, "legacy", false, false},
};
}  // namespace

std::span<const IntegratorInfo> integrators() { return kIntegrators; }

const IntegratorInfo& integrator_info(IntegratorKind k) {
  for (const auto& i : kIntegrators)
    if (i.kind == k) return i;
  throw std::logic_error("integrator_info: unknown IntegratorKind");
}

std::optional<IntegratorKind> integrator_from_name(std::string_view name) {
  for (const auto& i : kIntegrators)
    if (name == i.name) return i.kind;
  return std::nullopt;
}

std::string integrator_names() {
  std::string s;
  for (const auto& i : kIntegrators) s += (s.empty() ? "" : " | ") + std::string(i.name);
  return s;
}

IntegrationResult integrate(const Problem& p, const IntegratorSettings& s, const Recorder& rec) {
  switch (s.kind) {
    case IntegratorKind::Cvode: return integrate_cvode(p, s.cvode, rec);
    case IntegratorKind::Erk: return integrate_erk(p, s.erk, rec);
    case IntegratorKind::Rk4: return integrate_rk4(p, s.rk4, rec);
    case IntegratorKind::Legacy: break;
  }
  throw std::invalid_argument("integrate: the legacy loop flies a SixDof (integrate_legacy), not a Problem");
}

struct IntegratorSession::Impl {
  std::unique_ptr<detail::Stepper> stepper;
  IntegratorSettings settings;  ///< those `stepper` was made with
  detail::DriverWorkspace workspace;
  long created = 0;
};

namespace {
bool same_settings(const IntegratorSettings& a, const IntegratorSettings& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case IntegratorKind::Cvode: return a.cvode == b.cvode;
    case IntegratorKind::Erk: return a.erk == b.erk;
    case IntegratorKind::Rk4: return a.rk4 == b.rk4;
    case IntegratorKind::Legacy: break;
  }
  return false;
}
}  // namespace

IntegratorSession::IntegratorSession() : impl_(std::make_unique<Impl>()) {}
IntegratorSession::~IntegratorSession() = default;
IntegratorSession::IntegratorSession(IntegratorSession&&) noexcept = default;
IntegratorSession& IntegratorSession::operator=(IntegratorSession&&) noexcept = default;

long IntegratorSession::steppers_created() const noexcept { return impl_->created; }

IntegrationResult IntegratorSession::integrate(const Problem& p, const IntegratorSettings& s, const Recorder& rec) {
  IntegrationResult r;
  integrate(p, s, rec, r);
  return r;
}

void IntegratorSession::integrate(const Problem& p, const IntegratorSettings& s, const Recorder& rec,
                                  IntegrationResult& out) {
  detail::validate_problem(p);
  Impl& m = *impl_;
  if (!m.stepper || !same_settings(m.settings, s)) {
    m.stepper.reset();
    switch (s.kind) {
      case IntegratorKind::Cvode: m.stepper = detail::make_cvode_stepper(s.cvode); break;
      case IntegratorKind::Erk: m.stepper = detail::make_erk_stepper(s.erk); break;
      case IntegratorKind::Rk4: m.stepper = detail::make_rk4_stepper(s.rk4); break;
      case IntegratorKind::Legacy:
        throw std::invalid_argument("IntegratorSession: the legacy loop flies a SixDof, not a Problem");
    }
    m.settings = s;
    ++m.created;
  }
  detail::drive(p, *m.stepper, rec, &m.workspace, out);
}

}  // namespace balsim
