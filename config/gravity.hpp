#pragma once
// Local gravity from a site: the WGS84 normal gravity (Somigliana's closed formula) at the site's
// latitude, reduced to its height above the ellipsoid (NIMA TR8350.2, 3rd ed., eqs. 4-1 and 4-3).
// Normal gravity is the field of the ellipsoid: it leaves out the local anomaly (mountains, density
// below ground), whose free-air part is about 30 mGal rms over the Earth (3·10⁻⁴ m/s²); that is the
// standard uncertainty reported with it. A line that needs better measures g on site or takes it
// from a national gravity survey, and gives it as gravity_mps2 with gravity_u_mps2.
namespace tr::config {

double somigliana_gravity_mps2(double latitude_deg, double height_m);

inline constexpr double kNormalGravityUMps2 = 3e-4;

}  // namespace tr::config
