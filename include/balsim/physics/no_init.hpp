// balsim — the tag of the rhs's uninitialised flight point.
//
// The result structs of the models (EarthPoint, AeroOutput, ThrustOutput, MassProperties) and
// the FlightPoint that holds them zero their members by default, which every output relies on.
// Constructed with `no_init`, their Eigen members are left uninitialised instead (Eigen's own
// default constructor; the scalars keep their defaults): SixDof::rhs() uses that form, and writes
// every member it reads before reading it. Zeroing the whole ≈ 1 KB point, a burst of ≈ 70
// stores at the rhs's entry, measured ≈ 20 ns of robot9's 255-ns rhs; leaving the Eigen members
// alone saves 4–7 ns of it on the three vehicles (docs/performance.md §1f).
#pragma once

namespace balsim {

struct NoInit {
  explicit NoInit() = default;
};
inline constexpr NoInit no_init{};

}  // namespace balsim
