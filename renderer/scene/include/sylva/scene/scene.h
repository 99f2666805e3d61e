#pragma once
// SceneSpec: a validated scene request (schema/scene.schema.json) with its defaults applied.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "sylva/model/rule_set.h"
#include "sylva/model/terrain.h"
#include "sylva/scene/daylight.h"
#include "sylva/scene/json_schema.h"
#include "sylva/scene/output_format.h"

namespace sylva::scene {

// Limits that the schema cannot express alone, documented in the README.
inline constexpr std::size_t kMaxJsonDepth = 32;
// An animation's frames × width × height: 120 frames of 1280×720.
inline constexpr std::uint64_t kMaxAnimationPixels = 120ull * 1280ull * 720ull;

// The per-pixel channels a frame can come back with (output.channels, output.masks), as
// bits of SceneSpec::channels by their index here.
inline constexpr const char* kChannelNames[] = {"colour", "Z", "id", "class", "species", "normal", "motion"};
inline constexpr std::uint32_t kChannelCount = 7;
enum Channel : std::uint32_t { kColour = 1, kZ = 2, kId = 4, kClass = 8, kSpecies = 16, kNormal = 32, kMotion = 64 };
std::uint32_t channel_bit(std::string_view name);  // 0 for a name that is none
enum class Batching : std::uint8_t { Instanced, PerElement };
// How leaf clouds are drawn (method §6): depth impostors baked each view, the leaf-cloud mesh
// itself at every anchor (the reference), flat billboards without depth, or not at all.
enum class FoliageMode : std::uint8_t { Impostor, Geometry, Billboard, None };
// The season the forest is seen in (forest.season): each species' leaf colour of it, and
// leaf-off deciduous trees in winter (model::RuleSet::leaf_colour_in, leaf_off).
using Season = model::Season;
// A camera's projection (camera.h holds the mapping): a pinhole, an equidistant fisheye
// (r = f·θ, the image circle inscribed in the shorter side) or an orthographic view.
enum class Projection : std::uint8_t { Perspective, Fisheye, Orthographic };
// The sky (daylight.h): Preetham's clear sky for the sun, a two-colour gradient, or the CIE
// overcast sky (no sun).
enum class Sky : std::uint8_t { Physical, Gradient, Overcast };
// LiDAR (lidar.scanner, lidar.returns, lidar.classification; sylva/lidar/scan.h).
enum class Scanner : std::uint8_t { Airborne, Drone, Terrestrial };
enum class Returns : std::uint8_t { All, First, Last };
enum class PointClasses : std::uint8_t { Asprs, Sylva };

// The schema's names of the enumerations, each table written once (OutputFormat's is the
// table of output formats, output_format.h): name_of(value) and value_of<E>(name) (nullopt
// for a name that is none; OutputFormat::Unset has no name).
template <class E>
struct EnumName {
    E value;
    std::string_view name;
};
inline constexpr EnumName<Batching> kBatchingNames[] = {{Batching::Instanced, "instanced"}, {Batching::PerElement, "per_element"}};
inline constexpr EnumName<FoliageMode> kFoliageModeNames[] = {{FoliageMode::Impostor, "impostor"},
                                                              {FoliageMode::Geometry, "geometry"},
                                                              {FoliageMode::Billboard, "billboard"},
                                                              {FoliageMode::None, "none"}};
inline constexpr EnumName<Projection> kProjectionNames[] = {
    {Projection::Perspective, "perspective"}, {Projection::Fisheye, "fisheye"}, {Projection::Orthographic, "orthographic"}};
inline constexpr EnumName<Season> kSeasonNames[] = {
    {Season::Spring, "spring"}, {Season::Summer, "summer"}, {Season::Autumn, "autumn"}, {Season::Winter, "winter"}};
inline constexpr EnumName<Sky> kSkyNames[] = {{Sky::Physical, "physical"}, {Sky::Gradient, "gradient"}, {Sky::Overcast, "overcast"}};
inline constexpr EnumName<Scanner> kScannerNames[] = {
    {Scanner::Airborne, "airborne"}, {Scanner::Drone, "drone"}, {Scanner::Terrestrial, "terrestrial"}};
inline constexpr EnumName<Returns> kReturnsNames[] = {{Returns::All, "all"}, {Returns::First, "first"}, {Returns::Last, "last"}};
inline constexpr EnumName<PointClasses> kPointClassesNames[] = {{PointClasses::Asprs, "asprs"}, {PointClasses::Sylva, "sylva"}};
constexpr const auto& names_of(Scanner) { return kScannerNames; }
constexpr const auto& names_of(Returns) { return kReturnsNames; }
constexpr const auto& names_of(PointClasses) { return kPointClassesNames; }
constexpr const auto& names_of(Sky) { return kSkyNames; }
constexpr const auto& names_of(Batching) { return kBatchingNames; }
constexpr const auto& names_of(Season) { return kSeasonNames; }
constexpr const auto& names_of(Projection) { return kProjectionNames; }
constexpr const auto& names_of(FoliageMode) { return kFoliageModeNames; }
template <class E>
constexpr std::string_view name_of(E value) {
    for (const auto& n : names_of(value))
        if (n.value == value) return n.name;
    return {};
}
template <class E>
constexpr std::optional<E> value_of(std::string_view name) {
    for (const auto& n : names_of(E{}))
        if (n.name == name) return n.value;
    return std::nullopt;
}

struct SpeciesShare {
    std::string name;
    float weight = 1.0f;
    // The size of its canopy trees: the species' reference height (Default), a height
    // range in metres, or an age range in years (through the species' growth curve).
    enum class SizeBy : std::uint8_t { Default, Height, Age } size_by = SizeBy::Default;
    float size_min = 0.0f;
    float size_max = 0.0f;
    float elevation_min = -1e9f, elevation_max = 1e9f;  // forest.species[].elevation_m (absent: everywhere)
};

struct SceneSpec {
    std::uint32_t seed = 1;
    float time = 0.0f;
    struct Wind {
        glm::vec2 direction{1.0f, 0.0f};  // normalised
        float strength = 2.0f;
        float gustiness = 0.5f;
        float turbulence = 0.2f;
    } wind;
    struct Forest {
        std::uint32_t trees = 12;
        float spacing_m = 5.0f;
        bool has_area = false;
        float width_m = 0.0f;
        float depth_m = 0.0f;
        float density_per_ha = 0.0f;  // > 0: the area follows from trees ÷ density
        float clustering = 0.3f;
        float suppressed = 0.15f;
        std::vector<SpeciesShare> species;
        Season season = Season::Summer;
    } forest;
    struct Camera {
        bool automatic = true;  // no position/target given: frame the forest
        glm::vec3 position{0.0f};
        glm::vec3 target{0.0f};
        glm::vec3 up{0.0f, 1.0f, 0.0f};
        bool above_ground = true;  // position.y and target.y over the terrain under each (resolve_camera)
        Projection projection = Projection::Perspective;
        float fov_deg = 45.0f;        // perspective: vertical; fisheye: across the image circle (180 by default)
        float ortho_height_m = 0.0f;  // orthographic: the view's height, metres
        float near_m = 0.1f;
        float far_m = 2000.0f;
    } camera;                     // the first of `cameras`
    std::vector<Camera> cameras;  // every view, at least one
    // The light as drawn: parse_scene resolves a date, time and place to sun_direction and,
    // for a physical or overcast sky, sets sun_colour (through the air), sky_colour (the
    // sky's mean, the ambient light's colour), the horizon's colours and haze (from the
    // visibility) from the model (daylight.h).
    struct Light {
        glm::vec3 sun_direction{0.0f, 1.0f, 0.0f};  // normalised, toward the sun
        glm::vec3 sun_colour{1.0f};
        float sun_intensity = 3.0f;
        glm::vec3 sky_colour{0.3f, 0.5f, 0.9f};
        glm::vec3 horizon_colour{0.7f, 0.8f, 0.9f};      // the haze's colour (away from the sun)
        glm::vec3 horizon_sun_colour{0.7f, 0.8f, 0.9f};  // the haze's colour toward the sun
        float ambient = 0.5f;
        glm::vec3 ground_colour{0.1f, 0.2f, 0.05f};
        float haze = 0.004f;  // extinction per metre
        Sky sky = Sky::Physical;
        float turbidity = 2.2f;
        // A physical sky's model (clear_sky), for the sky pass; sky_scale its radiance's
        // factor to the frame's units (0: not physical).
        ClearSky clear{};
        float sky_scale = 0.0f;
    } light;
    struct Image {
        std::uint32_t width = 1280;
        std::uint32_t height = 720;
        std::uint32_t msaa = 1;
        float exposure = 1.0f;
    } image;
    OutputFormat format = OutputFormat::Unset;
    int quality = 90;                             // jpeg, webp
    std::string exr_compression = "rle";          // one of the schema's lossless names
    std::uint32_t channels = kColour | kZ | kId;  // of exr output
    std::uint32_t masks = 0;                      // PNG masks in the tar bundle
    bool coco = false;                            // COCO annotations in the tar bundle
    struct Gltf {                                 // glb output (output.gltf)
        bool flat = false;                        // every tree its own node, no EXT_mesh_gpu_instancing
        bool animation = true;                    // frames > 1: the wind as skins and animation channels
        std::uint32_t max_mb = 512;               // the file's bound, MiB (refused over it, before it is made)
    } gltf;
    std::uint32_t frames = 1;
    float fps = 12.0f;
    Batching batching = Batching::Instanced;
    FoliageMode foliage = FoliageMode::Impostor;
    struct Tessellation {  // negative: the device's default
        float max_level = -1.0f;
        float alpha = 0.75f;
        float full_detail_distance = -1.0f;
        float half_distance = -1.0f;
        float lod_distance = -1.0f;
    } tessellation;
    struct Lod {  // negative: the device's default
        float coarse_px = -1.0f;
        float cull_px = -1.0f;
        bool frustum_cull = true;
        float tree_px = -1.0f;  // trees shorter on screen are drawn as impostors (0: never)
        float tree_band = 0.25f;
    } lod;
    struct Shadows {  // 0 / negative: the device's default
        bool enabled = true;
        int cascades = 0;
        int resolution = 0;
        float softness = -1.0f;
    } shadows;
    // terrain: a procedural relief (relief_m > 0), a decoded height map (map), or level ground.
    struct Terrain {
        float relief_m = 0.0f;
        float scale_m = 400.0f;
        float roughness = 0.5f;
        std::uint32_t seed = 1;  // the scene's unless given
        float extent_m = 0.0f;   // 0: from the forest's area
        float max_slope_deg = 35.0f;
        std::shared_ptr<const model::Terrain> map;  // height_map, decoded (its cells and heights in metres)
        std::uint64_t map_hash = 0;                 // XXH3 of the map's samples (the forest cache's key)
        bool level() const { return relief_m <= 0.0f && !map; }
    } terrain;
    bool ambient_occlusion = true;
    bool forest_floor = true;  // ground.floor: litter, needles, moss and grass by the canopy
    struct Undergrowth {       // ground.undergrowth
        float density = 1.2f;  // plants a square metre in the open (0: none)
        float distance_m = 30.0f;
    } undergrowth;
    // lidar: a scan of the forest instead of a picture (sylva/lidar/scan.h). Every field has
    // its scanner's default applied (the schema's descriptions list them).
    struct Lidar {
        Scanner scanner = Scanner::Airborne;
        // airborne and drone: a flight over `area` (0: the forest's planting rectangle) in
        // parallel lines along `heading_deg` (0: north, 90: east), `line_spacing_m` apart (0:
        // the swath less 30 % overlap), the mirror sweeping ±scan_angle_deg across the track
        // scan_rate_hz times a second (0: as many as make the along- and across-track spacing
        // equal).
        float altitude_m = 0.0f;  // over the ground's highest point under the flight
        float speed_mps = 0.0f;
        float scan_angle_deg = 0.0f;
        float pulse_rate_hz = 0.0f;
        float scan_rate_hz = 0.0f;
        float line_spacing_m = 0.0f;
        float heading_deg = 0.0f;
        float area_width_m = 0.0f, area_depth_m = 0.0f;
        // terrestrial: scanner positions (x, z; y over the ground under it), a full turn in
        // horizontal_step_deg steps, elevations from min to max in vertical_step_deg steps.
        std::vector<glm::vec3> positions;
        float horizontal_step_deg = 0.0f;
        float vertical_step_deg = 0.0f;
        float min_elevation_deg = 0.0f, max_elevation_deg = 0.0f;
        // every scanner
        float max_range_m = 0.0f;
        float divergence_mrad = 0.0f;      // full beam divergence (1/e²)
        float range_noise_m = 0.0f;        // standard deviation of the measured range
        float return_separation_m = 0.0f;  // nearer surfaces than this along a pulse merge into one return
        std::uint32_t max_returns = 5;
        Returns returns = Returns::All;
        PointClasses classification = PointClasses::Asprs;
        std::uint32_t seed = 1;      // the scene's unless given
        float raster_cell_m = 0.0f;  // the tar's CHM, DSM and DTM (0: 0.5 m)
    };
    std::optional<Lidar> lidar;
    bool ground_truth = false;  // quality.preset ground_truth (already applied to foliage and lod)

    struct Bark {              // empty / 0: each species' own exemplar, the default tiles
        std::string exemplar;  // a loaded exemplar's name (assets/bark/NAME.*) for every species
        int tile_size = 0;     // texels a tile side
        int edge_colours = 0;  // Wang edge colours per direction
    } bark;

    // The request in canonical form (defaults applied, keys sorted): equal scenes give
    // equal text. Used for caching and ETags.
    std::string canonical;
};

// A refused scene: every issue names its field (a JSON pointer) and what is allowed.
class SceneError : public std::runtime_error {
public:
    explicit SceneError(std::vector<SchemaIssue> issues, bool malformed = false);
    SceneError(const std::string& field, const std::string& message, bool malformed = false)
        : SceneError(std::vector<SchemaIssue>{{field, message}}, malformed) {}
    const std::vector<SchemaIssue>& issues() const { return issues_; }
    // True when the text was not JSON at all (HTTP 400), false for an invalid scene (422).
    bool malformed() const { return malformed_; }

private:
    std::vector<SchemaIssue> issues_;
    bool malformed_ = false;
};

// The embedded schema file.
const JsonSchema& scene_schema();
std::string_view scene_schema_text();

// JSON text as a request body is read (model::parse_json_text): UTF-8, JSON without
// NaN/Infinity, nesting at most kMaxJsonDepth levels, no key twice in an object; not yet
// validated. Otherwise SceneError, malformed, naming "/" (or the repeated key's pointer)
// and the byte offset.
nlohmann::json parse_json(std::string_view json_text);
// parse_json, then parse_scene_json. Throws SceneError.
SceneSpec parse_scene(std::string_view json_text);
SceneSpec parse_scene_json(const nlohmann::json& doc);

// Height maps by name (terrain.height_map.asset): the folder parse_scene looks in for
// NAME.png, .tif, .tiff or .exr, set once at start-up from the asset set (empty: none; a
// named map is then refused). Maps read are kept, by name.
void set_height_map_dir(const std::filesystem::path& dir);
// A height map file's bytes decoded (OpenImageIO): an integer map's black and white at
// `range` (required), a float map's samples as metres (or 0 → range.x, 1 → range.y when
// given). Throws SceneError at `field` naming what is wrong.
std::shared_ptr<const model::Terrain> decode_height_map(std::string_view bytes, float cell_m, const glm::vec2* range,
                                                        const std::string& field);

}  // namespace sylva::scene
