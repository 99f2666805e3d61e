#pragma once
// Daylight from the literature: the sun's position for a date, time and place (the NOAA
// solar calculator's algorithm, after Meeus, "Astronomical Algorithms"), and a clear sky's
// radiance, the sun's colour through the air and the aerial perspective of a visibility
// (Preetham, Shirley & Smits 1999, "A Practical Analytic Model for Daylight"; Kasten &
// Young 1989's air mass; Koschmieder's visibility). World axes: x east, y up, −z north.
#include <glm/glm.hpp>

namespace sylva::scene {

// A moment and a place: a civil date and local clock time at `utc_offset_h` hours from UTC
// (east positive), the latitude (north positive) and longitude (east positive) in degrees.
struct SolarMoment {
    int year = 2026, month = 6, day = 21;
    double local_hours = 12.0;  // 0 ≤ h < 24
    double utc_offset_h = 0.0;
    double latitude_deg = 0.0, longitude_deg = 0.0;
};

struct SunPosition {
    double elevation_deg = 0.0;  // above the horizon, with standard refraction
    double azimuth_deg = 0.0;    // from north, clockwise (east 90)
    double declination_deg = 0.0;
};

// The sun's apparent position (within about 0.02° over 1900–2100: NREL's SPA reference case
// is matched to 0.01°, tests/unit/test_daylight.cpp).
SunPosition solar_position(const SolarMoment& m);
// The unit direction toward a sun at that azimuth and elevation (x east, y up, −z north).
glm::vec3 sun_direction(double azimuth_deg, double elevation_deg);

// A clear sky (Preetham): the Perez distribution's five coefficients for luminance Y and
// chromaticity x, y, and the zenith's values divided by the distribution there, so that
// Y(θ, γ) = zenith.Y · F_Y(θ, γ) for a view θ from the zenith, γ from the sun.
struct ClearSky {
    glm::vec3 perez[5];  // A…E, each for (Y, x, y)
    glm::vec3 zenith;    // (Y_z / F_Y(0, θs), x_z / F_x(0, θs), y_z / F_y(0, θs)); Y in kcd/m²
    glm::vec3 sun_dir;
};
// Turbidity 2 (very clear) to 10 (hazy); the sun at least 0.5° up (lower is clamped there).
ClearSky clear_sky(glm::vec3 sun_dir, float turbidity);
// Linear sRGB radiance of the sky in direction `dir` (unit; below the horizon the horizon's),
// in kcd/m² (Y).
glm::vec3 sky_radiance(const ClearSky& sky, glm::vec3 dir);
// The share of sunlight (linear sRGB, 1 outside the air) that reaches the ground through
// Rayleigh scattering and the turbidity's aerosols, for a sun at `elevation_deg`.
glm::vec3 sun_transmittance(double elevation_deg, float turbidity);
// Koschmieder: the extinction per metre at which black fades to 2 % contrast at
// `visibility_km` (3.912 / V).
float extinction_per_metre(float visibility_km);

}  // namespace sylva::scene
