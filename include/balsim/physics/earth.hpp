// balsim — the Earth model: where a point of F_I is, which way is down, what gravity and which
// frame rates act there (docs/earth.md).
//
// One interface, two Earths, chosen once per flight (EarthSpec, vehicle.hpp):
//
//   Flat   BALSIM's Earth (SM 1081 §2.2): F_I is inertial, its origin at the launch site,
//          z_I down. altitude = h_ASL(0) − z_I, height = −z_I, ḣ = −ż_I, gravity
//          (0, 0, g(h)) along +z_I with g from GravitySpec (2.9,5–6), no frame rates,
//          local NED = F_I, ground position (x_I, y_I).
//   Wgs84  the rotating WGS-84 ellipsoid. F_I is the NED frame of the launch site (geodetic
//          latitude φ0, longitude λ0, ellipsoidal height h0 = launch.altitude_m), fixed to the
//          Earth and turning with it at ω_E about the spin axis. The equations of motion stay
//          in F_I (the launch-frame formulation) with the Coriolis term −2 Ω × v and the
//          centrifugal term −Ω × (Ω × R) (the latter inside the normal gravity vector, which
//          GeographicLib gives as gravitation + centrifugal). A point r_I of F_I is the
//          Earth-centred, Earth-fixed (ECEF) point R = R0 + L_EI r_I; its geodetic latitude,
//          longitude and height h come from GeographicLib::Geocentric (Karney's exact
//          conversion); altitude = h (the ellipsoid is the reference surface: no geoid),
//          height = h − h0, ḣ = −d · v (d the local geodetic down), local NED from (φ, λ).
//          Gravity: GeographicLib::NormalGravity::WGS84 (the WGS-84 normal field, centrifugal
//          included), or point mass + J2 (EarthGravity::J2) with the centrifugal term added.
//
// Units: SI, radians. Frames: F_I (launch NED), ECEF (x through λ = 0 on the equator, z to the
// North pole). Immutable after construction; locate() is a pure function.
#pragma once

#include "balsim/physics/frames.hpp"
#include "balsim/physics/no_init.hpp"

namespace balsim {

/// What the Earth model says at one point of F_I.
struct EarthPoint {
  EarthPoint() = default;
  explicit EarthPoint(NoInit) : gravity_I(), L_IN() {}  ///< Eigen members uninitialised (no_init.hpp)
  double altitude_m = 0.0;        ///< above the reference surface (sea level / ellipsoid) [m]
  double height_m = 0.0;          ///< above the launch point's reference height [m]
  Vec3 gravity_I = Vec3::Zero();  ///< gravity (rotating Earth: incl. centrifugal), F_I [m/s²]
  double latitude_rad = 0.0;      ///< geodetic latitude (flat: the launch site's) [rad]
  double longitude_rad = 0.0;     ///< longitude (flat: the launch site's) [rad]
  Mat3 L_IN = Mat3::Identity();   ///< local NED components → F_I components
};

/// A geodesic on the WGS-84 ellipsoid (GeographicLib::Geodesic).
struct GeodesicLine {
  double distance_m = 0.0;     ///< length of the geodesic [m]
  double azimuth_rad = 0.0;    ///< azimuth at the first point, clockwise from North [rad]
};

class Earth {
 public:
  /// Throws InputError for a latitude outside [−90°, 90°], a non-finite longitude or J2.
  Earth(const EarthSpec& earth, const GravitySpec& gravity, const LaunchSpec& launch);

  bool flat() const noexcept { return flat_; }
  /// The Earth's angular velocity relative to inertial space, F_I components (0 when flat) [rad/s].
  const Vec3& omega_I() const noexcept { return omega_I_; }

  /// Altitude and height at r_I (the flat Earth inline: h_ASL(0) − z_I, −z_I). The rest of
  /// EarthPoint is filled only on the rotating Earth (locate_wgs84).
  void heights(const Vec3& r_I, EarthPoint& p) const {
    if (flat_) {
      p.altitude_m = h0_ - r_I.z();
      p.height_m = -r_I.z();
    } else {
      locate_wgs84(r_I, p);
    }
  }
  /// Rate of climb ḣ of a ground velocity v_I at a located point (flat: −ż_I).
  double climb_rate(const EarthPoint& p, const Vec3& v_I) const {
    return flat_ ? -v_I.z() : -p.L_IN.col(2).dot(v_I);
  }
  /// Gravity vector at a located point, F_I, with the flat Earth's g(h) [m/s²] given.
  Vec3 gravity_I(const EarthPoint& p, double g_flat) const {
    return flat_ ? Vec3(0.0, 0.0, g_flat) : p.gravity_I;
  }

  /// Rotating Earth: everything at r_I (geodetic position, local NED, gravity).
  void locate_wgs84(const Vec3& r_I, EarthPoint& p) const;
  /// ECEF position of a point of F_I [m].
  Vec3 ecef(const Vec3& r_I) const { return R0_ + L_EI_ * r_I; }
  /// F_I → ECEF rotation.
  const Mat3& L_EI() const noexcept { return L_EI_; }
  /// Normal potential U (gravitation + centrifugal, GeographicLib's sign: gravity = ∇U) at
  /// r_I, for the Jacobi integral ½|v|² − U [m²/s²]. Rotating Earth only.
  double potential(const Vec3& r_I) const;
  /// Geodesic from the launch site to (lat, lon) [rad].
  GeodesicLine geodesic_from_site(double lat_rad, double lon_rad) const;
  double site_latitude_rad() const noexcept { return lat0_; }
  double site_longitude_rad() const noexcept { return lon0_; }

 private:
  Vec3 gravity_ecef(const Vec3& R) const;

  bool flat_ = true;
  EarthGravity gravity_model_ = EarthGravity::Normal;
  double j2_ = 0.0;
  double h0_ = 0.0, lat0_ = 0.0, lon0_ = 0.0;
  Vec3 R0_ = Vec3::Zero();          ///< ECEF of the F_I origin [m]
  Mat3 L_EI_ = Mat3::Identity();    ///< F_I → ECEF
  Vec3 omega_I_ = Vec3::Zero();     ///< Earth rate in F_I [rad/s]
};

/// Local NED → ECEF rotation at geodetic (lat, lon) [rad]: columns north, east, down.
Mat3 ned_to_ecef(double lat_rad, double lon_rad) noexcept;

}  // namespace balsim
