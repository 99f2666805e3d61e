// The sun's position against published reference values, and the clear sky's model.
#include <gtest/gtest.h>

#include <cmath>

#include "sylva/scene/daylight.h"

using namespace sylva::scene;

namespace {
double angle_between(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }
}  // namespace

TEST(SolarPosition, MatchesNrelSpaReferenceCase) {
    // Reda & Andreas (NREL TP-560-34302), the report's example: 2003-10-17 12:30:30 at −7 h,
    // 39.742476° N 105.1786° W: topocentric zenith 50.11162°, azimuth 194.34024° (at 820 mbar
    // and 11 °C, which refract 0.004° less than the standard atmosphere assumed here).
    const SunPosition p = solar_position({2003, 10, 17, 12.0 + 30.0 / 60.0 + 30.0 / 3600.0, -7.0, 39.742476, -105.1786});
    EXPECT_NEAR(90.0 - p.elevation_deg, 50.11162, 0.02);
    EXPECT_NEAR(angle_between(p.azimuth_deg, 194.34024), 0.0, 0.02);
}

TEST(SolarPosition, NoonElevationIsNinetyLessLatitudeAndDeclination) {
    // At local solar noon the sun stands 90° − |latitude − declination| high (and due south
    // north of the tropics). Greenwich on the June solstice of 2026 (declination +23.44°) and
    // Munich at the March equinox (declination about 0).
    struct Case {
        int month, day;
        double lat, lon, offset, declination, tolerance;
    } cases[] = {{6, 21, 51.4769, 0.0, 0.0, 23.44, 0.05}, {3, 20, 48.137, 11.575, 1.0, 0.0, 0.5}};
    for (const Case& c : cases) {
        double best = -90.0, best_azimuth = 0.0, best_declination = 0.0;
        for (int minute = 9 * 60; minute <= 15 * 60; ++minute) {
            const SunPosition p = solar_position({2026, c.month, c.day, minute / 60.0, c.offset, c.lat, c.lon});
            if (p.elevation_deg > best) {
                best = p.elevation_deg;
                best_azimuth = p.azimuth_deg;
                best_declination = p.declination_deg;
            }
        }
        EXPECT_NEAR(best_declination, c.declination, c.tolerance) << c.lat;
        EXPECT_NEAR(best, 90.0 - std::abs(c.lat - best_declination), 0.03) << c.lat;  // refraction adds < 0.02°
        EXPECT_NEAR(angle_between(best_azimuth, 180.0), 0.0, 0.3) << c.lat;
    }
}

TEST(SolarPosition, MorningSunIsInTheEastAndDirectionFollowsTheAxes) {
    const SunPosition p = solar_position({2026, 3, 20, 8.0, 0.0, 0.0, 0.0});
    EXPECT_NEAR(p.azimuth_deg, 90.0, 1.0);  // equator, equinox: rises due east
    // On the equator at the equinox the elevation is 90° less the hour angle: 4 h and the
    // equation of time's 7.4 min before noon.
    EXPECT_NEAR(p.elevation_deg, 90.0 - 15.0 * (4.0 + 7.4 / 60.0), 0.3);
    const glm::vec3 east = sun_direction(90.0, 0.0), north = sun_direction(0.0, 0.0), up = sun_direction(0.0, 90.0);
    EXPECT_NEAR(east.x, 1.0f, 1e-6f);
    EXPECT_NEAR(north.z, -1.0f, 1e-6f);
    EXPECT_NEAR(up.y, 1.0f, 1e-6f);
}

TEST(ClearSky, BrighterTowardTheSunBlueAtTheZenithAndRedderLowSun) {
    const glm::vec3 sun = sun_direction(180.0, 45.0);
    const ClearSky sky = clear_sky(sun, 2.5f);
    const glm::vec3 zenith = sky_radiance(sky, {0, 1, 0});
    // Preetham's zenith luminance for T 2.5, sun 45° up: about 6 kcd/m².
    const float yz = 0.2126f * zenith.x + 0.7152f * zenith.y + 0.0722f * zenith.z;
    EXPECT_GT(yz, 3.0f);
    EXPECT_LT(yz, 10.0f);
    EXPECT_GT(zenith.z, zenith.x * 1.3f);  // blue sky
    const glm::vec3 near_sun = sky_radiance(sky, glm::normalize(sun + glm::vec3(0.0f, 0.0f, 0.05f)));
    const glm::vec3 opposite = sky_radiance(sky, glm::normalize(glm::vec3(0.0f, 0.7f, -0.7f)));
    EXPECT_GT(near_sun.y, 2.0f * opposite.y);
    const glm::vec3 high = sun_transmittance(60.0, 2.5f), low = sun_transmittance(5.0, 2.5f);
    EXPECT_GT(high.z / high.x, low.z / low.x * 1.5f);  // a low sun is redder
    EXPECT_GT(high.y, 0.7f);
    EXPECT_LT(high.y, 0.95f);
    EXPECT_NEAR(extinction_per_metre(30.0f) * 30000.0f, 3.912f, 1e-4f);
}

// ---- The scene's light: the sun by date, time and place, the sky, the visibility ----

#include "sylva/scene/scene.h"

namespace {
std::vector<SchemaIssue> light_issues(const std::string& light) {
    try {
        parse_scene(R"({"light": )" + light + "}");
    } catch (const SceneError& e) {
        return e.issues();
    }
    return {};
}
bool refused_at(const std::string& light, const std::string& field, const std::string& part) {
    for (const auto& i : light_issues(light))
        if (i.field == field && i.message.find(part) != std::string::npos) return true;
    return false;
}
}  // namespace

TEST(SceneLight, TheSunOfADateTimeAndPlaceGivesItsDirection) {
    const auto s = parse_scene(
        R"({"light": {"sun": {"date": "2003-10-17", "time": "12:30:30", "utc_offset": -7, "latitude": 39.742476, "longitude": -105.1786}}})");
    // Zenith 50.11°, azimuth 194.34° (south-south-west): x east, y up, −z north.
    EXPECT_NEAR(glm::degrees(std::acos(s.light.sun_direction.y)), 50.11, 0.02);
    EXPECT_NEAR(glm::degrees(std::atan2(s.light.sun_direction.x, -s.light.sun_direction.z)) + 360.0, 194.34, 0.02);
    EXPECT_GT(s.light.sun_direction.z, 0.9f * std::cos(glm::radians(39.9f)));  // toward the south
}

TEST(SceneLight, BadSunsAreRefusedNamingTheField) {
    EXPECT_TRUE(refused_at(R"({"sun": {"date": "2026-06-21", "time": "23:30", "latitude": 48, "longitude": 11}})", "/light/sun",
                           "below the horizon"));
    EXPECT_TRUE(
        refused_at(R"({"sun": {"date": "2026-02-30", "time": "12:00", "latitude": 48, "longitude": 11}})", "/light/sun/date", "not a day"));
    EXPECT_TRUE(refused_at(R"({"sun": {"date": "2026-6-21", "time": "12:00", "latitude": 48, "longitude": 11}})", "/light/sun/date", ""));
    EXPECT_TRUE(refused_at(R"({"sun": {"date": "2026-06-21", "time": "25:00", "latitude": 48, "longitude": 11}})", "/light/sun/time", ""));
    EXPECT_TRUE(refused_at(R"({"sun": {"date": "2026-06-21", "time": "12:00", "latitude": 48}})", "/light/sun/longitude", "required"));
    EXPECT_TRUE(
        refused_at(R"({"sun": {"date": "2026-06-21", "time": "12:00", "latitude": 91, "longitude": 11}})", "/light/sun/latitude", ""));
    EXPECT_TRUE(
        refused_at(R"({"sun_direction": [0, 1, 0], "sun": {"date": "2026-06-21", "time": "12:00", "latitude": 48, "longitude": 11}})",
                   "/light/sun", "not both"));
    EXPECT_TRUE(refused_at(R"({"sun_direction": [0, -1, 0.2]})", "/light/sun_direction", "below the horizon"));
    EXPECT_TRUE(light_issues(R"({"sun_direction": [0, -1, 0.2], "sky": "gradient"})").empty());  // as before
    EXPECT_TRUE(refused_at(R"({"sky": "starry"})", "/light/sky", ""));
    EXPECT_TRUE(refused_at(R"({"visibility_km": 0})", "/light/visibility_km", ""));
    EXPECT_TRUE(refused_at(R"({"turbidity": 11})", "/light/turbidity", ""));
}

TEST(SceneLight, APhysicalSkyReddensALowSunAndTheVisibilitySetsTheHaze) {
    const auto high = parse_scene(R"({"light": {"sun_direction": [0, 1, 0.3]}})");
    const auto low = parse_scene(R"({"light": {"sun_direction": [0, 0.08, 1]}})");
    EXPECT_EQ(high.light.sky, Sky::Physical);
    EXPECT_GT(high.light.sky_scale, 0.0f);
    EXPECT_GT(high.light.sun_colour.z / high.light.sun_colour.x, 1.5f * low.light.sun_colour.z / low.light.sun_colour.x);
    EXPECT_GT(high.light.sky_colour.z, high.light.sky_colour.x);  // a blue sky lights the shade
    EXPECT_NEAR(high.light.haze, 3.912f / 30000.0f, 1e-8f);       // clear air by default
    EXPECT_NEAR(parse_scene(R"({"light": {"visibility_km": 2}})").light.haze, 3.912f / 2000.0f, 1e-7f);
    EXPECT_NEAR(parse_scene(R"({"light": {"visibility_km": 2, "haze": 0.01}})").light.haze, 0.01f, 1e-9f);  // haze wins
    // The gradient keeps the colours given.
    const auto g = parse_scene(R"({"light": {"sky": "gradient", "sky_colour": [0.1, 0.2, 0.3], "sun_colour": [1, 0.5, 0.25]}})");
    EXPECT_EQ(g.light.sky_scale, 0.0f);
    EXPECT_EQ(g.light.sky_colour, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(g.light.sun_colour, glm::vec3(1.0f, 0.5f, 0.25f));
}

TEST(SceneLight, AnOvercastSkyHasNoSunAndAGreyZenithThreeTimesItsHorizon) {
    const auto s = parse_scene(R"({"light": {"sky": "overcast"}})");
    EXPECT_EQ(s.light.sun_intensity, 0.0f);
    EXPECT_EQ(s.light.sun_colour, glm::vec3(0.0f));
    EXPECT_NEAR(s.light.sky_colour.y / s.light.horizon_colour.y, 3.0f, 1e-5f);
    EXPECT_NEAR(s.light.sky_colour.x / s.light.sky_colour.z, 0.93f, 0.05f);  // grey
}
