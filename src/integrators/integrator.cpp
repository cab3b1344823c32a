#include "balsim/integrators/integrator.hpp"

#include <stdexcept>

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

}  // namespace balsim
