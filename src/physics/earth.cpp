// balsim — the Earth model: flat (SM 1081 §2.2) or rotating WGS-84. See physics/earth.hpp.
#include "balsim/physics/earth.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/NormalGravity.hpp>

#include <cmath>
#include <numbers>

#include "balsim/error.hpp"

namespace balsim {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
const GeographicLib::NormalGravity& normal() { return GeographicLib::NormalGravity::WGS84(); }
}  // namespace

Mat3 ned_to_ecef(double lat, double lon) noexcept {
  const double sf = std::sin(lat), cf = std::cos(lat), sl = std::sin(lon), cl = std::cos(lon);
  Mat3 M;
  // columns: north (−sinφ cosλ, −sinφ sinλ, cosφ), east (−sinλ, cosλ, 0), down (−cosφ cosλ, −cosφ sinλ, −sinφ)
  M << -sf * cl, -sl, -cf * cl,
       -sf * sl, cl, -cf * sl,
       cf, 0.0, -sf;
  return M;
}

Earth::Earth(const EarthSpec& e, const GravitySpec&, const LaunchSpec& launch)
    : flat_(e.model == EarthModel::Flat), gravity_model_(e.gravity), j2_(e.j2), h0_(launch.altitude_m),
      lat0_(e.latitude_rad), lon0_(e.longitude_rad) {
  if (flat_) return;
  if (!(std::abs(lat0_) <= std::numbers::pi / 2))
    throw InputError("launch.latitude_deg", "got " + message_number(lat0_ * kDeg) +
                                                "; expected a geodetic latitude in [-90, 90] deg");
  if (!std::isfinite(lon0_))
    throw InputError("launch.longitude_deg", "expected a finite longitude [deg]");
  if (!std::isfinite(j2_) || !(std::abs(j2_) < 0.1))
    throw InputError("environment.j2", "got " + message_number(j2_) + "; expected a J2 of order 1e-3");
  double X, Y, Z;
  GeographicLib::Geocentric::WGS84().Forward(lat0_ * kDeg, lon0_ * kDeg, h0_, X, Y, Z);
  R0_ = Vec3(X, Y, Z);
  L_EI_ = ned_to_ecef(lat0_, lon0_);
  omega_I_ = L_EI_.transpose() * Vec3(0.0, 0.0, normal().AngularVelocity());
}

Vec3 Earth::gravity_ecef(const Vec3& R) const {
  const auto& ng = normal();
  if (gravity_model_ == EarthGravity::Normal) {
    double gx, gy, gz;
    ng.U(R.x(), R.y(), R.z(), gx, gy, gz);  // gravitation + centrifugal
    return Vec3(gx, gy, gz);
  }
  // Point mass + J2 (zonal harmonic of degree 2), then the centrifugal ω²(X, Y, 0).
  const double GM = ng.MassConstant(), a = ng.EquatorialRadius(), w = ng.AngularVelocity();
  const double r2 = R.squaredNorm(), r = std::sqrt(r2), z2r2 = R.z() * R.z() / r2;
  const double k = 1.5 * j2_ * a * a / r2;
  const double c = -GM / (r2 * r);
  return Vec3(c * R.x() * (1.0 + k * (1.0 - 5.0 * z2r2)) + w * w * R.x(),
              c * R.y() * (1.0 + k * (1.0 - 5.0 * z2r2)) + w * w * R.y(),
              c * R.z() * (1.0 + k * (3.0 - 5.0 * z2r2)));
}

void Earth::locate_wgs84(const Vec3& r_I, EarthPoint& p) const {
  const Vec3 R = ecef(r_I);
  double lat, lon, h;
  GeographicLib::Geocentric::WGS84().Reverse(R.x(), R.y(), R.z(), lat, lon, h);
  if (!std::isfinite(h))
    throw OutOfModelRange("WGS-84 Earth: position not finite (ECEF " + message_number(R.x()) + ", " +
                          message_number(R.y()) + ", " + message_number(R.z()) + " m)");
  p.altitude_m = h;
  p.height_m = h - h0_;
  p.latitude_rad = lat / kDeg;
  p.longitude_rad = lon / kDeg;
  p.L_IN = L_EI_.transpose() * ned_to_ecef(p.latitude_rad, p.longitude_rad);
  p.gravity_I = L_EI_.transpose() * gravity_ecef(R);
}

double Earth::potential(const Vec3& r_I) const {
  const Vec3 R = ecef(r_I);
  if (gravity_model_ == EarthGravity::Normal) {
    double gx, gy, gz;
    return normal().U(R.x(), R.y(), R.z(), gx, gy, gz);
  }
  const auto& ng = normal();
  const double GM = ng.MassConstant(), a = ng.EquatorialRadius(), w = ng.AngularVelocity();
  const double r2 = R.squaredNorm(), r = std::sqrt(r2), s2 = R.z() * R.z() / r2;
  // V = GM/r (1 − J2 (a/r)² P2(sin φc)), P2 = (3 s² − 1)/2; centrifugal ½ ω² (X² + Y²).
  return GM / r * (1.0 - j2_ * a * a / r2 * 0.5 * (3.0 * s2 - 1.0)) +
         0.5 * w * w * (R.x() * R.x() + R.y() * R.y());
}

GeodesicLine Earth::geodesic_from_site(double lat, double lon) const {
  double s12, azi1, azi2;
  GeographicLib::Geodesic::WGS84().Inverse(lat0_ * kDeg, lon0_ * kDeg, lat * kDeg, lon * kDeg, s12, azi1, azi2);
  return {s12, azi1 / kDeg};
}

}  // namespace balsim
