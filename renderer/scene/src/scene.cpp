// Parsing a scene: schema validation, defaults, the canonical form (see scene.h).
#include "sylva/scene/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include <xxhash.h>
#include <glm/gtc/constants.hpp>

#include "sylva/model/json_text.h"

extern const unsigned char kSceneSchemaText[];

namespace sylva::scene {

// terrain_map.cpp
std::string base64_decode(std::string_view in, const std::string& field);
std::shared_ptr<const model::Terrain> height_map_asset(const std::string& name, float cell_m, const glm::vec2* range,
                                                       const std::string& field);

namespace {

// The views of a camera_path (see the schema): an orbit, a line or a stereo pair.
std::vector<SceneSpec::Camera> camera_path(const nlohmann::json& c, std::vector<SchemaIssue>& issues) {
    auto vec3 = [](const nlohmann::json& a) { return glm::vec3(a[0].get<float>(), a[1].get<float>(), a[2].get<float>()); };
    std::vector<SceneSpec::Camera> out;
    const std::string kind = c["kind"];
    const glm::vec3 target = vec3(c["target"]);
    SceneSpec::Camera base;
    base.automatic = false;
    base.fov_deg = c["fov_deg"].get<float>();
    base.target = target;
    const int views = c["views"].get<int>();
    if (kind == "orbit") {
        const float r = c["radius"].get<float>(), h = c["height"].get<float>();
        for (int k = 0; k < views; ++k) {
            const float a = -2.3561945f + 6.2831853f * static_cast<float>(k) / static_cast<float>(views);  // from the south-west
            SceneSpec::Camera v = base;
            v.position = glm::vec3(target.x + r * std::cos(a), h, target.z + r * std::sin(a));
            out.push_back(v);
        }
    } else if (kind == "line") {
        if (!c.contains("from") || !c.contains("to")) {
            issues.push_back({c.contains("from") ? "/camera_path/to" : "/camera_path/from", "a line needs from and to"});
            return out;
        }
        const glm::vec3 a = vec3(c["from"]), b = vec3(c["to"]);
        for (int k = 0; k < views; ++k) {
            SceneSpec::Camera v = base;
            v.position = views == 1 ? a : a + (b - a) * (static_cast<float>(k) / static_cast<float>(views - 1));
            out.push_back(v);
        }
    } else {  // stereo
        if (!c.contains("position")) {
            issues.push_back({"/camera_path/position", "a stereo pair needs the rig's position"});
            return out;
        }
        const glm::vec3 p = vec3(c["position"]);
        const glm::vec3 d = target - p;
        const glm::vec3 right = glm::cross(d, glm::vec3(0.0f, 1.0f, 0.0f));
        if (glm::length(right) < 1e-4f) {
            issues.push_back({"/camera_path/target", "must not be straight above or below the rig"});
            return out;
        }
        const glm::vec3 half = glm::normalize(right) * (0.5f * c["baseline"].get<float>());
        for (float side : {-1.0f, 1.0f}) {
            SceneSpec::Camera v = base;
            v.position = p + side * half;
            v.target = target + side * half;  // parallel axes
            out.push_back(v);
        }
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
        const glm::vec3 d = out[i].target - out[i].position;
        if (glm::length(d) < 1e-4f || glm::length(glm::cross(glm::normalize(d), out[i].up)) < 1e-4f) {
            issues.push_back(
                {"/camera_path/target", "view " + std::to_string(i) + " would look straight up or down, or stand on the target"});
            break;
        }
    }
    return out;
}

}  // namespace

std::uint32_t channel_bit(std::string_view name) {
    for (std::uint32_t i = 0; i < kChannelCount; ++i)
        if (name == kChannelNames[i]) return 1u << i;
    return 0;
}

using nlohmann::json;

namespace {

std::string join(const std::vector<SchemaIssue>& issues) {
    std::string s;
    for (const auto& i : issues) s += (s.empty() ? "" : "; ") + i.field + ": " + i.message;
    return s;
}

glm::vec3 vec3(const json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()}; }

std::size_t depth_of(const json& j) {
    std::size_t d = 0;
    if (j.is_structured())
        for (const auto& v : j) d = std::max(d, depth_of(v));
    return d + (j.is_structured() ? 1 : 0);
}

}  // namespace

SceneError::SceneError(std::vector<SchemaIssue> issues, bool malformed)
    : std::runtime_error(join(issues)), issues_(std::move(issues)), malformed_(malformed) {}

std::string_view scene_schema_text() { return reinterpret_cast<const char*>(kSceneSchemaText); }

const JsonSchema& scene_schema() {
    static const JsonSchema schema(json::parse(scene_schema_text()));
    return schema;
}

json parse_json(std::string_view text) {
    try {
        return model::parse_json_text(text, kMaxJsonDepth);
    } catch (const model::JsonTextError& e) {
        throw SceneError(e.pointer().empty() ? "/" : e.pointer(), e.what(), true);
    }
}

namespace {
// light.sun: the date, time and place, to the sun's direction (daylight.h).
void read_sun_moment(const json& sun, SceneSpec::Light& light, std::vector<SchemaIssue>& issues) {
    SolarMoment m;
    const std::string date = sun["date"].get<std::string>(), time = sun["time"].get<std::string>();
    m.year = std::stoi(date.substr(0, 4));
    m.month = std::stoi(date.substr(5, 2));
    m.day = std::stoi(date.substr(8, 2));
    static constexpr int kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    const bool leap = (m.year % 4 == 0 && m.year % 100 != 0) || m.year % 400 == 0;
    if (m.year < 1900 || m.year > 2100) issues.push_back({"/light/sun/date", date + ": the year must be 1900 to 2100"});
    if (m.day > kDays[m.month - 1] || (m.month == 2 && m.day == 29 && !leap))
        issues.push_back({"/light/sun/date", date + " is not a day of the calendar"});
    m.local_hours = std::stoi(time.substr(0, 2)) + std::stoi(time.substr(3, 2)) / 60.0 +
                    (time.size() > 5 ? std::stoi(time.substr(6, 2)) / 3600.0 : 0.0);
    m.utc_offset_h = sun["utc_offset"].get<double>();
    m.latitude_deg = sun["latitude"].get<double>();
    m.longitude_deg = sun["longitude"].get<double>();
    const SunPosition p = solar_position(m);
    if (p.elevation_deg <= 0.0) {
        char text[160];
        std::snprintf(text, sizeof text, "the sun is %.1f° below the horizon then and there (azimuth %.1f°): Sylva draws daylight",
                      -p.elevation_deg, p.azimuth_deg);
        issues.push_back({"/light/sun", text});
        return;
    }
    light.sun_direction = sun_direction(p.azimuth_deg, p.elevation_deg);
}

// The sky model's share of the light (SceneSpec::Light): a physical sky's sun colour, mean
// sky colour and horizon colours; an overcast sky's grey gradient and no sun.
constexpr float kSkyScale = 0.058f;  // frame units per kcd/m²: a clear sky's zenith with the sun 53° up is 0.4
void resolve_sky(SceneSpec::Light& light) {
    if (light.sky == Sky::Overcast) {
        // CIE overcast: L(h) = L_z (1 + 2 sin h) / 3 (sky_radiance's gradient with exponent 1).
        light.sun_intensity = 0.0f;
        light.sun_colour = glm::vec3(0.0f);
        light.sky_colour = glm::vec3(2.25f, 2.3f, 2.4f);  // as bright as a camera exposed for it sees it
        light.horizon_colour = light.horizon_sun_colour = light.sky_colour / 3.0f;
        return;
    }
    if (light.sky != Sky::Physical) return;
    const glm::vec3 sun = light.sun_direction;
    const float elevation = glm::degrees(std::asin(std::clamp(sun.y, 0.0f, 1.0f)));
    light.clear = clear_sky(sun, light.turbidity);
    light.sky_scale = kSkyScale;
    const glm::vec3 zenith_sun = sun_transmittance(90.0, light.turbidity);
    light.sun_colour = light.sun_colour * sun_transmittance(elevation, light.turbidity) / zenith_sun;
    // The sky's mean radiance seen by a level surface (cosine-weighted), and the horizon's
    // six degrees up toward and away from the sun (the haze's colours).
    glm::vec3 sum(0.0f);
    float weight = 0.0f;
    constexpr int kRings = 8, kSegments = 16;
    for (int r = 0; r < kRings; ++r) {
        const float h = (float(r) + 0.5f) / kRings * glm::half_pi<float>();
        for (int a = 0; a < kSegments; ++a) {
            const float az = (float(a) + 0.5f) / kSegments * glm::two_pi<float>();
            const glm::vec3 dir(std::cos(h) * std::sin(az), std::sin(h), std::cos(h) * std::cos(az));
            const float w = std::sin(h) * std::cos(h);  // cos θ · solid angle's sin θ
            sum += w * sky_radiance(light.clear, dir);
            weight += w;
        }
    }
    light.sky_colour = kSkyScale * sum / weight;
    const glm::vec2 toward = glm::length(glm::vec2(sun.x, sun.z)) > 1e-4f ? glm::normalize(glm::vec2(sun.x, sun.z)) : glm::vec2(1.0f, 0.0f);
    const float up = std::sin(glm::radians(6.0f)), across = std::cos(glm::radians(6.0f));
    light.horizon_sun_colour = kSkyScale * sky_radiance(light.clear, {toward.x * across, up, toward.y * across});
    light.horizon_colour = kSkyScale * sky_radiance(light.clear, {-toward.x * across, up, -toward.y * across});
}
// lidar, each field's default by its scanner (the schema's descriptions list them).
void read_lidar(const json& L, SceneSpec& s, std::vector<SchemaIssue>& issues) {
    SceneSpec::Lidar l;
    l.scanner = value_of<Scanner>(L["scanner"].get<std::string>()).value_or(Scanner::Airborne);
    const bool flight = l.scanner != Scanner::Terrestrial;
    const std::size_t k = l.scanner == Scanner::Airborne ? 0 : l.scanner == Scanner::Drone ? 1 : 2;
    const std::string scanner(name_of(l.scanner));
    const auto num = [&](const char* key, std::array<float, 3> by_scanner) {
        return L.contains(key) ? L[key].get<float>() : by_scanner[k];
    };
    for (const char* key : {"altitude_m", "speed_mps", "scan_angle_deg", "scan_rate_hz", "line_spacing_m", "area"})
        if (!flight && L.contains(key))
            issues.push_back({std::string("/lidar/") + key, "is for airborne and drone scanners, not terrestrial"});
    for (const char* key : {"positions", "horizontal_step_deg", "vertical_step_deg", "elevation_deg"})
        if (flight && L.contains(key)) issues.push_back({std::string("/lidar/") + key, "is for the terrestrial scanner, not " + scanner});
    l.altitude_m = num("altitude_m", {300.0f, 60.0f, 0.0f});
    l.speed_mps = num("speed_mps", {50.0f, 6.0f, 0.0f});
    l.scan_angle_deg = num("scan_angle_deg", {20.0f, 35.0f, 0.0f});
    l.pulse_rate_hz = num("pulse_rate_hz", {300000.0f, 100000.0f, 500000.0f});
    l.scan_rate_hz = num("scan_rate_hz", {0.0f, 0.0f, 0.0f});
    l.line_spacing_m = num("line_spacing_m", {0.0f, 0.0f, 0.0f});
    l.heading_deg = L["heading_deg"].get<float>();
    if (L.contains("area")) {
        l.area_width_m = L["area"]["width"].get<float>();
        l.area_depth_m = L["area"]["depth"].get<float>();
    }
    if (L.contains("positions"))
        for (const auto& p : L["positions"]) l.positions.push_back(vec3(p));
    else if (!flight) l.positions.push_back({0.0f, 1.5f, 0.0f});
    l.horizontal_step_deg = num("horizontal_step_deg", {0.0f, 0.0f, 0.2f});
    l.vertical_step_deg = num("vertical_step_deg", {0.0f, 0.0f, 0.2f});
    l.min_elevation_deg = L.contains("elevation_deg") ? L["elevation_deg"][0].get<float>() : -45.0f;
    l.max_elevation_deg = L.contains("elevation_deg") ? L["elevation_deg"][1].get<float>() : 90.0f;
    if (!flight && !(l.max_elevation_deg > l.min_elevation_deg))
        issues.push_back({"/lidar/elevation_deg", "must be [lowest, highest] with lowest < highest"});
    l.max_range_m = num("max_range_m", {1500.0f, 300.0f, 150.0f});
    l.divergence_mrad = num("divergence_mrad", {0.5f, 1.0f, 0.35f});
    l.range_noise_m = num("range_noise_m", {0.02f, 0.015f, 0.005f});
    l.return_separation_m = num("return_separation_m", {1.0f, 0.6f, 0.3f});
    l.max_returns = L["max_returns"].get<std::uint32_t>();
    l.returns = value_of<Returns>(L["returns"].get<std::string>()).value_or(Returns::All);
    l.classification = value_of<PointClasses>(L["classification"].get<std::string>()).value_or(PointClasses::Asprs);
    l.seed = L.contains("seed") ? L["seed"].get<std::uint32_t>() : s.seed;
    l.raster_cell_m = L["raster_cell_m"].get<float>();
    if (flight && l.altitude_m >= l.max_range_m)
        issues.push_back(
            {"/lidar/max_range_m", "must exceed the altitude (" + std::to_string(int(l.altitude_m)) + " m): no pulse would come back"});
    s.lidar = std::move(l);
}
}  // namespace

SceneSpec parse_scene(std::string_view text) { return parse_scene_json(parse_json(text)); }

SceneSpec parse_scene_json(const json& input) {
    if (depth_of(input) > kMaxJsonDepth)
        throw SceneError("/", "JSON nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels", true);
    auto issues = scene_schema().validate(input);
    if (!issues.empty()) throw SceneError(std::move(issues));
    json j = scene_schema().with_defaults(input);

    SceneSpec s;
    s.seed = j["seed"].get<std::uint32_t>();
    s.time = j["time"].get<float>();
    const auto& w = j["wind"];
    const glm::vec2 wd(w["direction"][0].get<float>(), w["direction"][1].get<float>());
    if (glm::length(wd) < 1e-6f) issues.push_back({"/wind/direction", "must not be the zero vector"});
    else s.wind.direction = glm::normalize(wd);
    s.wind.strength = w["strength"].get<float>();
    s.wind.gustiness = w["gustiness"].get<float>();
    s.wind.turbulence = w["turbulence"].get<float>();
    const auto& f = j["forest"];
    s.forest.trees = f["trees"].get<std::uint32_t>();
    s.forest.spacing_m = f["spacing"].get<float>();
    s.forest.clustering = f["clustering"].get<float>();
    s.forest.suppressed = f["suppressed"].get<float>();
    s.forest.season = value_of<Season>(f["season"].get<std::string>()).value_or(Season::Summer);
    if (f.contains("density")) {
        s.forest.density_per_ha = f["density"].get<float>();
        if (f.contains("area"))
            issues.push_back({"/forest/density", "give the area or the density, not both (the density sets the area for the trees)"});
        // Unless the spacing is given, canopy trunks keep 0.55 of the mean distance.
        const bool spacing_given =
            input.is_object() && input.contains("forest") && input["forest"].is_object() && input["forest"].contains("spacing");
        if (!spacing_given) s.forest.spacing_m = std::max(0.5f, 0.55f * std::sqrt(10000.0f / s.forest.density_per_ha));
    }
    if (f.contains("area")) {
        s.forest.has_area = true;
        s.forest.width_m = f["area"]["width"].get<float>();
        s.forest.depth_m = f["area"]["depth"].get<float>();
    } else if (s.forest.density_per_ha > 0.0f) {
        const float side = std::sqrt(static_cast<float>(s.forest.trees) * 10000.0f / s.forest.density_per_ha);
        s.forest.width_m = side;
        s.forest.depth_m = side;
    } else {
        const float side = 1.6f * s.forest.spacing_m * std::sqrt(static_cast<float>(s.forest.trees));
        s.forest.width_m = side;
        s.forest.depth_m = side;
    }
    for (std::size_t i = 0; i < f["species"].size(); ++i) {
        const auto& sp = f["species"][i];
        SpeciesShare share{sp["name"], sp["weight"].get<float>()};
        const std::string at = "/forest/species/" + std::to_string(i);
        if (sp.contains("height") && sp.contains("age")) issues.push_back({at + "/age", "give a height or an age range, not both"});
        for (const char* key : {"height", "age"})
            if (sp.contains(key)) {
                share.size_by = std::string_view(key) == "height" ? SpeciesShare::SizeBy::Height : SpeciesShare::SizeBy::Age;
                share.size_min = sp[key][0].get<float>();
                share.size_max = sp[key][1].get<float>();
                if (share.size_min > share.size_max) issues.push_back({at + "/" + key, "must be [min, max] with min <= max"});
            }
        if (sp.contains("elevation_m")) {
            share.elevation_min = sp["elevation_m"][0].get<float>();
            share.elevation_max = sp["elevation_m"][1].get<float>();
            if (share.elevation_min > share.elevation_max) issues.push_back({at + "/elevation_m", "must be [min, max] with min <= max"});
        }
        s.forest.species.push_back(share);
    }

    // A camera's projection and the fields that go with it (the schema's ranges are those
    // of every projection): a perspective field of view of 5 to 120°, a fisheye's of 90 to
    // 180° (180 unless given), an orthographic view by its height and not by an angle. The
    // canonical form holds the angle that is used (none for orthographic).
    std::vector<std::pair<json::json_pointer, json>> fov_in_canonical;  // null: none
    auto read_projection = [&](const json& c, const std::string& at, SceneSpec::Camera& cam) {
        const json::json_pointer where(at);
        const json* given = input.contains(where) && input.at(where).is_object() ? &input.at(where) : nullptr;
        const bool fov_given = given && given->contains("fov_deg"), height_given = c.contains("ortho_height_m");
        const std::string kind = c["projection"].get<std::string>();
        cam.projection = value_of<Projection>(kind).value_or(Projection::Perspective);
        const std::string fov_text = fov_given ? (*given)["fov_deg"].dump() : std::string();
        if (cam.projection == Projection::Perspective && cam.fov_deg > 120.0f)
            issues.push_back({at + "/fov_deg", fov_text + " is above 120 for a perspective camera (5 to 120; a fisheye takes 90 to 180)"});
        if (cam.projection == Projection::Fisheye) {
            if (!fov_given) {
                cam.fov_deg = 180.0f;
                fov_in_canonical.emplace_back(where, 180);
            } else if (cam.fov_deg < 90.0f) {
                issues.push_back({at + "/fov_deg", fov_text + " is below 90 for a fisheye camera (90 to 180)"});
            }
        }
        if (cam.projection == Projection::Orthographic) {
            if (fov_given)
                issues.push_back(
                    {at + "/fov_deg", "an orthographic camera has no field of view: leave fov_deg out and give ortho_height_m"});
            if (!height_given)
                issues.push_back({at + "/ortho_height_m", "an orthographic camera needs ortho_height_m, the view's height in metres"});
            fov_in_canonical.emplace_back(where, nullptr);
        } else if (height_given) {
            issues.push_back({at + "/ortho_height_m", "only for an orthographic camera (this one is " + kind + ")"});
        }
        if (height_given) cam.ortho_height_m = c["ortho_height_m"].get<float>();
    };

    // One camera object (of `camera` or an entry of `cameras`) at the JSON pointer `at`.
    auto read_camera = [&](const json& c, const std::string& at) {
        SceneSpec::Camera cam;
        const bool has_pos = c.contains("position"), has_target = c.contains("target");
        if (has_pos != has_target)
            issues.push_back({at + (has_pos ? "/target" : "/position"), "camera position and target go together: give both or neither"});
        cam.automatic = !has_pos;
        if (has_pos) cam.position = vec3(c["position"]);
        if (has_target) cam.target = vec3(c["target"]);
        cam.above_ground = c["above_ground"].get<bool>();
        cam.up = vec3(c["up"]);
        cam.fov_deg = c["fov_deg"].get<float>();
        read_projection(c, at, cam);
        cam.near_m = c["near"].get<float>();
        cam.far_m = c["far"].get<float>();
        if (!(cam.far_m > cam.near_m)) issues.push_back({at + "/far", "must be greater than near (" + std::to_string(cam.near_m) + ")"});
        if (glm::length(cam.up) < 1e-6f) issues.push_back({at + "/up", "must not be the zero vector"});
        if (has_pos && has_target) {
            const glm::vec3 d = cam.target - cam.position;
            if (glm::length(d) < 1e-4f) issues.push_back({at + "/target", "must differ from the camera position"});
            else if (glm::length(glm::cross(glm::normalize(d), glm::normalize(cam.up))) < 1e-4f)
                issues.push_back({at + "/up",
                                  "must not be parallel to the view direction (a camera looking straight up or down needs another up, such "
                                  "as [0, 0, 1])"});
        }
        return cam;
    };
    const bool camera_given = input.is_object() && input.contains("camera");
    if (j.contains("camera_path")) {
        if (camera_given || j.contains("cameras")) issues.push_back({"/camera_path", "give one of camera, cameras and camera_path"});
        s.cameras = camera_path(j["camera_path"], issues);
        if (s.cameras.empty()) s.cameras.push_back(SceneSpec::Camera{});
        s.camera = s.cameras.front();
    } else if (j.contains("cameras")) {
        if (camera_given) issues.push_back({"/cameras", "give camera or cameras, not both"});
        for (std::size_t i = 0; i < j["cameras"].size(); ++i)
            s.cameras.push_back(read_camera(j["cameras"][i], "/cameras/" + std::to_string(i)));
        s.camera = s.cameras.front();
    } else {
        s.camera = read_camera(j["camera"], "/camera");
        s.cameras = {s.camera};
    }

    for (const auto& [where, fov] : fov_in_canonical) {
        if (fov.is_null()) j[where].erase("fov_deg");
        else j[where]["fov_deg"] = fov;
    }

    const auto& l = j["light"];
    const json* light_given = input.contains("light") && input["light"].is_object() ? &input["light"] : nullptr;
    s.light.sky = value_of<Sky>(l["sky"].get<std::string>()).value_or(Sky::Physical);
    s.light.turbidity = l["turbidity"].get<float>();
    if (l.contains("sun")) {
        if (light_given && light_given->contains("sun_direction"))
            issues.push_back({"/light/sun", "give the sun's direction or its date, time and place, not both"});
        read_sun_moment(l["sun"], s.light, issues);
    } else {
        const glm::vec3 sun = vec3(l["sun_direction"]);
        if (glm::length(sun) < 1e-6f) issues.push_back({"/light/sun_direction", "must not be the zero vector"});
        else s.light.sun_direction = glm::normalize(sun);
        if (s.light.sky == Sky::Physical && s.light.sun_direction.y < 0.0f)
            issues.push_back({"/light/sun_direction", "points below the horizon: a physical sky needs the sun above it (y > 0)"});
    }
    s.light.sun_colour = vec3(l["sun_colour"]);
    s.light.sun_intensity = l["sun_intensity"].get<float>();
    s.light.sky_colour = vec3(l["sky_colour"]);
    s.light.horizon_colour = vec3(l["horizon_colour"]);
    s.light.horizon_sun_colour = s.light.horizon_colour;
    s.light.ambient = l["ambient"].get<float>();
    s.light.ground_colour = vec3(l["ground_colour"]);
    s.light.haze = l.contains("haze") ? l["haze"].get<float>() : extinction_per_metre(l["visibility_km"].get<float>());
    resolve_sky(s.light);

    const auto& im = j["image"];
    s.image.width = im["width"].get<std::uint32_t>();
    s.image.height = im["height"].get<std::uint32_t>();
    s.image.msaa = im["msaa"].get<std::uint32_t>();
    s.image.exposure = im["exposure"].get<float>();

    const auto& o = j["output"];
    if (o.contains("format")) {
        s.format = value_of<OutputFormat>(o["format"].get<std::string>()).value_or(OutputFormat::Png);
    }
    s.channels = 0;
    for (const auto& name : o["channels"]) s.channels |= channel_bit(name.get<std::string>());
    s.masks = 0;
    for (const auto& name : o["masks"]) s.masks |= channel_bit(name.get<std::string>());
    s.coco = o["coco"].get<bool>();
    s.quality = o["quality"].get<int>();
    s.exr_compression = o["exr_compression"].get<std::string>();
    s.gltf.flat = o["gltf"]["flat"].get<bool>();
    s.gltf.animation = o["gltf"]["animation"].get<bool>();
    s.gltf.max_mb = o["gltf"]["max_mb"].get<std::uint32_t>();
    s.frames = o["frames"].get<std::uint32_t>();
    s.fps = o["fps"].get<float>();
    const std::uint64_t views = s.cameras.size();
    if (views * s.frames * s.image.width * s.image.height > kMaxAnimationPixels) {
        const bool many = views > 1;
        issues.push_back({many ? "/cameras" : "/output/frames",
                          std::string(many ? "cameras × frames" : "frames") + " × width × height must be at most " +
                              std::to_string(kMaxAnimationPixels) + " (120 frames of 1280×720), got " +
                              (many ? std::to_string(views) + " × " : std::string()) + std::to_string(s.frames) + " × " +
                              std::to_string(s.image.width) + " × " + std::to_string(s.image.height)});
    }

    s.batching = value_of<Batching>(j["quality"]["batching"].get<std::string>()).value_or(Batching::Instanced);
    const auto& q = j["quality"];
    s.ground_truth = q["preset"].get<std::string>() == "ground_truth";
    if (s.ground_truth) {
        const json* given = input.is_object() && input.contains("quality") && input["quality"].is_object() ? &input["quality"] : nullptr;
        if (given && given->contains("foliage") && q["foliage"] != "geometry")
            issues.push_back(
                {"/quality/foliage", "the ground_truth preset draws foliage as geometry; leave foliage out or set it to geometry"});
        if (given && given->contains("lod") && (*given)["lod"].is_object())
            for (const char* k : {"coarse_px", "cull_px", "tree_px"})
                if ((*given)["lod"].contains(k) && q["lod"][k] != 0)
                    issues.push_back(
                        {std::string("/quality/lod/") + k, "the ground_truth preset sets it to 0; leave it out or set it to 0"});
    }
    const std::string fm = s.ground_truth ? std::string("geometry") : q["foliage"].get<std::string>();
    s.foliage = value_of<FoliageMode>(fm).value_or(FoliageMode::Impostor);
    const auto& t = j["quality"]["tessellation"];
    auto opt = [&](const char* k) { return t.contains(k) ? t[k].get<float>() : -1.0f; };
    s.tessellation.max_level = opt("max_level");
    s.tessellation.alpha = t["alpha"].get<float>();
    s.tessellation.full_detail_distance = opt("full_detail_distance");
    s.tessellation.half_distance = opt("half_distance");
    s.tessellation.lod_distance = opt("lod_distance");
    const auto& lod = j["quality"]["lod"];
    s.lod.coarse_px = s.ground_truth ? 0.0f : lod.contains("coarse_px") ? lod["coarse_px"].get<float>() : -1.0f;
    s.lod.cull_px = s.ground_truth ? 0.0f : lod.contains("cull_px") ? lod["cull_px"].get<float>() : -1.0f;
    s.lod.frustum_cull = lod["frustum_cull"].get<bool>();
    s.lod.tree_px = s.ground_truth ? 0.0f : lod.contains("tree_px") ? lod["tree_px"].get<float>() : -1.0f;
    s.lod.tree_band = lod["tree_band"].get<float>();
    const auto& sh = j["quality"]["shadows"];
    s.shadows.enabled = sh["enabled"].get<bool>();
    if (sh.contains("cascades")) s.shadows.cascades = sh["cascades"].get<int>();
    if (sh.contains("resolution")) s.shadows.resolution = sh["resolution"].get<int>();
    if (sh.contains("softness")) s.shadows.softness = sh["softness"].get<float>();
    s.ambient_occlusion = j["quality"]["ambient_occlusion"].get<bool>();
    s.forest_floor = j["ground"]["floor"].get<bool>();
    s.undergrowth.density = j["ground"]["undergrowth"]["density"].get<float>();
    s.undergrowth.distance_m = j["ground"]["undergrowth"]["distance_m"].get<float>();
    const auto& land = j["terrain"];
    s.terrain.relief_m = land["relief_m"].get<float>();
    s.terrain.scale_m = land["scale_m"].get<float>();
    s.terrain.roughness = land["roughness"].get<float>();
    s.terrain.seed = land.contains("seed") ? land["seed"].get<std::uint32_t>() : s.seed;
    s.terrain.extent_m = land.contains("extent_m") ? land["extent_m"].get<float>() : 0.0f;
    s.terrain.max_slope_deg = land["max_slope_deg"].get<float>();
    if (land.contains("height_map")) {
        const auto& m = land["height_map"];
        if (s.terrain.relief_m > 0.0f) issues.push_back({"/terrain/relief_m", "give a relief or a height map, not both"});
        const bool data = m.contains("data"), asset = m.contains("asset");
        if (data == asset) {
            issues.push_back({"/terrain/height_map", "give the map's data (base64) or an asset name: one of them"});
        } else if (issues.empty()) {
            glm::vec2 range(0.0f);
            const bool has_range = m.contains("height_range_m");
            if (has_range) range = glm::vec2(m["height_range_m"][0].get<float>(), m["height_range_m"][1].get<float>());
            if (has_range && !(range.y > range.x))
                throw SceneError("/terrain/height_map/height_range_m", "must be [low, high] with low < high");
            const float cell = m["cell_m"].get<float>();
            if (data) {
                const std::string field = "/terrain/height_map/data";
                s.terrain.map =
                    decode_height_map(base64_decode(m["data"].get<std::string>(), field), cell, has_range ? &range : nullptr, field);
            } else {
                s.terrain.map =
                    height_map_asset(m["asset"].get<std::string>(), cell, has_range ? &range : nullptr, "/terrain/height_map/asset");
            }
            const auto& hs = s.terrain.map->heights();
            s.terrain.map_hash = XXH3_64bits(hs.data(), hs.size() * sizeof(float));
        }
    }

    if (j.contains("lidar")) read_lidar(j["lidar"], s, issues);
    // An explicit format's limits (a still format's animation may still be a CLI sequence).
    if (s.format != OutputFormat::Unset)
        for (auto& i : delivery_issues(s, s.format, true)) issues.push_back(std::move(i));

    const auto& bk = j["bark"];
    if (bk.contains("exemplar")) s.bark.exemplar = bk["exemplar"].get<std::string>();
    if (bk.contains("tile_size")) s.bark.tile_size = bk["tile_size"].get<int>();
    if (bk.contains("edge_colors")) s.bark.edge_colours = bk["edge_colors"].get<int>();

    if (!issues.empty()) throw SceneError(std::move(issues));
    try {
        s.canonical = j.dump();
    } catch (const json::type_error& e) {  // 316: a string of a document not read by parse_json
        throw SceneError("/", std::string("a string is not UTF-8: ") + e.what(), true);
    }
    return s;
}

}  // namespace sylva::scene
