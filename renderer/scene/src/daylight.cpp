// The sun's position and a clear sky (see daylight.h).
#include "sylva/scene/daylight.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sylva::scene {

namespace {
constexpr double kPi = std::numbers::pi;
double rad(double d) { return d * kPi / 180.0; }
double deg(double r) { return r * 180.0 / kPi; }

// The Julian day of a Gregorian calendar date at 0h UT (Meeus, ch. 7).
double julian_day(int year, int month, int day) {
    if (month <= 2) {
        year -= 1;
        month += 12;
    }
    const int a = year / 100;
    const int b = 2 - a + a / 4;
    return std::floor(365.25 * (year + 4716)) + std::floor(30.6001 * (month + 1)) + day + b - 1524.5;
}

// Standard atmospheric refraction (degrees) at a true elevation (NOAA's fit, after Saemundsson
// above 5° and Bennett's low-elevation polynomial below).
double refraction_deg(double e) {
    if (e > 85.0) return 0.0;
    const double t = std::tan(rad(e));
    double arcsec;
    if (e > 5.0) arcsec = 58.1 / t - 0.07 / (t * t * t) + 0.000086 / std::pow(t, 5.0);
    else if (e > -0.575) arcsec = 1735.0 + e * (-518.2 + e * (103.4 + e * (-12.79 + e * 0.711)));
    else arcsec = -20.772 / t;
    return arcsec / 3600.0;
}
}  // namespace

SunPosition solar_position(const SolarMoment& m) {
    // Julian centuries since J2000.0 of the moment in UT (UT taken for TT: ΔT's minute moves
    // the sun by 0.001°).
    const double jd = julian_day(m.year, m.month, m.day) + (m.local_hours - m.utc_offset_h) / 24.0;
    const double t = (jd - 2451545.0) / 36525.0;
    const double l0 = std::fmod(280.46646 + t * (36000.76983 + t * 0.0003032), 360.0);  // mean longitude
    const double g = 357.52911 + t * (35999.05029 - 0.0001537 * t);                     // mean anomaly
    const double e = 0.016708634 - t * (0.000042037 + 0.0000001267 * t);                // orbit's eccentricity
    const double c = std::sin(rad(g)) * (1.914602 - t * (0.004817 + 0.000014 * t)) + std::sin(rad(2 * g)) * (0.019993 - 0.000101 * t) +
                     std::sin(rad(3 * g)) * 0.000289;  // equation of the centre
    const double omega = 125.04 - 1934.136 * t;
    const double lambda = l0 + c - 0.00569 - 0.00478 * std::sin(rad(omega));  // apparent longitude
    const double eps0 = 23.0 + (26.0 + (21.448 - t * (46.815 + t * (0.00059 - t * 0.001813))) / 60.0) / 60.0;
    const double eps = eps0 + 0.00256 * std::cos(rad(omega));  // obliquity, corrected
    const double decl = std::asin(std::sin(rad(eps)) * std::sin(rad(lambda)));
    const double y = std::tan(rad(eps / 2)) * std::tan(rad(eps / 2));
    const double eq_time_min =
        4.0 * deg(y * std::sin(2 * rad(l0)) - 2 * e * std::sin(rad(g)) + 4 * e * y * std::sin(rad(g)) * std::cos(2 * rad(l0)) -
                  0.5 * y * y * std::sin(4 * rad(l0)) - 1.25 * e * e * std::sin(2 * rad(g)));
    // True solar time and the hour angle (0 at solar noon, positive after it).
    const double tst = std::fmod(m.local_hours * 60.0 + eq_time_min + 4.0 * m.longitude_deg - 60.0 * m.utc_offset_h + 1440.0 * 4, 1440.0);
    const double hour_angle = tst / 4.0 < 0.0 ? tst / 4.0 + 180.0 : tst / 4.0 - 180.0;
    const double lat = rad(m.latitude_deg);
    const double cos_zenith =
        std::clamp(std::sin(lat) * std::sin(decl) + std::cos(lat) * std::cos(decl) * std::cos(rad(hour_angle)), -1.0, 1.0);
    const double zenith = std::acos(cos_zenith);
    double azimuth;
    const double denom = std::cos(lat) * std::sin(zenith);
    if (std::abs(denom) < 1e-12) {
        azimuth = m.latitude_deg > 0 ? 180.0 : 0.0;  // the sun overhead or at a pole
    } else {
        const double a = deg(std::acos(std::clamp((std::sin(lat) * cos_zenith - std::sin(decl)) / denom, -1.0, 1.0)));
        azimuth = hour_angle > 0.0 ? std::fmod(a + 180.0, 360.0) : std::fmod(540.0 - a, 360.0);
    }
    SunPosition p;
    const double true_elevation = 90.0 - deg(zenith);
    p.elevation_deg = true_elevation + refraction_deg(true_elevation);
    p.azimuth_deg = azimuth;
    p.declination_deg = deg(decl);
    return p;
}

glm::vec3 sun_direction(double azimuth_deg, double elevation_deg) {
    const double a = rad(azimuth_deg), el = rad(elevation_deg);
    return glm::normalize(glm::vec3(float(std::sin(a) * std::cos(el)), float(std::sin(el)), float(-std::cos(a) * std::cos(el))));
}

namespace {
// Perez et al.'s distribution for coefficients (a, b, c, d, e), componentwise.
glm::vec3 perez(const glm::vec3 (&k)[5], float cos_theta, float gamma, float cos_gamma) {
    return (1.0f + k[0] * glm::exp(k[1] / cos_theta)) * (1.0f + k[2] * glm::exp(k[3] * gamma) + k[4] * (cos_gamma * cos_gamma));
}
float sun_zenith_of(glm::vec3 sun_dir) { return std::acos(std::clamp(sun_dir.y, std::sin(glm::radians(0.5f)), 1.0f)); }
}  // namespace

ClearSky clear_sky(glm::vec3 sun_dir, float turbidity) {
    ClearSky s;
    const float t = std::clamp(turbidity, 1.7f, 10.0f);
    s.sun_dir = glm::normalize(sun_dir);
    const float ts = sun_zenith_of(s.sun_dir);
    // Preetham et al., appendix A.2: the distribution's coefficients against turbidity.
    s.perez[0] = {0.1787f * t - 1.4630f, -0.0193f * t - 0.2592f, -0.0167f * t - 0.2608f};
    s.perez[1] = {-0.3554f * t + 0.4275f, -0.0665f * t + 0.0008f, -0.0950f * t + 0.0092f};
    s.perez[2] = {-0.0227f * t + 5.3251f, -0.0004f * t + 0.2125f, -0.0079f * t + 0.2102f};
    s.perez[3] = {0.1206f * t - 2.5771f, -0.0641f * t - 0.8989f, -0.0441f * t - 1.6537f};
    s.perez[4] = {-0.0670f * t + 0.3703f, -0.0033f * t + 0.0452f, -0.0109f * t + 0.0529f};
    // The zenith's luminance (kcd/m²) and chromaticity.
    const float chi = (4.0f / 9.0f - t / 120.0f) * (std::numbers::pi_v<float> - 2.0f * ts);
    const float yz = (4.0453f * t - 4.9710f) * std::tan(chi) - 0.2155f * t + 2.4192f;
    const float ts2 = ts * ts, ts3 = ts2 * ts, t2 = t * t;
    const float xz = t2 * (0.00166f * ts3 - 0.00375f * ts2 + 0.00209f * ts) +
                     t * (-0.02903f * ts3 + 0.06377f * ts2 - 0.03202f * ts + 0.00394f) +
                     (0.11693f * ts3 - 0.21196f * ts2 + 0.06052f * ts + 0.25886f);
    const float yc = t2 * (0.00275f * ts3 - 0.00610f * ts2 + 0.00317f * ts) +
                     t * (-0.04214f * ts3 + 0.08970f * ts2 - 0.04153f * ts + 0.00516f) +
                     (0.15346f * ts3 - 0.26756f * ts2 + 0.06670f * ts + 0.26688f);
    s.zenith = glm::vec3(std::max(yz, 0.0f), xz, yc) / perez(s.perez, 1.0f, ts, std::cos(ts));
    return s;
}

glm::vec3 sky_radiance(const ClearSky& sky, glm::vec3 dir) {
    const float cos_theta = std::max(dir.y, 0.01f);
    const float cos_gamma = std::clamp(glm::dot(dir, sky.sun_dir), -1.0f, 1.0f);
    const glm::vec3 yxy = sky.zenith * perez(sky.perez, cos_theta, std::acos(cos_gamma), cos_gamma);
    // xyY → XYZ → linear sRGB (D65).
    const float big_y = yxy.x, x = yxy.y, y = std::max(yxy.z, 1e-4f);
    const glm::vec3 xyz(x * big_y / y, big_y, (1.0f - x - y) * big_y / y);
    const glm::mat3 to_rgb(3.2406f, -0.9689f, 0.0557f, -1.5372f, 1.8758f, -0.2040f, -0.4986f, 0.0415f, 1.0570f);
    return glm::max(to_rgb * xyz, glm::vec3(0.0f));
}

glm::vec3 sun_transmittance(double elevation_deg, float turbidity) {
    const double z = 90.0 - std::clamp(elevation_deg, 0.0, 90.0);
    const double air_mass = 1.0 / (std::cos(rad(z)) + 0.50572 * std::pow(96.07995 - z, -1.6364));  // Kasten & Young
    // Rayleigh optical depth (Leckner) and the aerosols' (Ångström, α 1.3, β from turbidity
    // as Preetham et al. relate them) at the red, green and blue primaries' wavelengths (µm).
    const double beta = std::max(0.04608 * turbidity - 0.04586, 0.0);
    const double wavelengths[3] = {0.61, 0.55, 0.465};
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
        const double l = wavelengths[i];
        const double tau = 0.008735 * std::pow(l, -4.08) + beta * std::pow(l, -1.3);
        out[i] = float(std::exp(-air_mass * tau));
    }
    return out;
}

float extinction_per_metre(float visibility_km) { return 3.912f / (std::max(visibility_km, 1e-3f) * 1000.0f); }

}  // namespace sylva::scene
