#pragma once
// A LiDAR scan of the posed forest (scene lidar): the scanner's pulses (PulsePattern: an
// airborne or drone flight in parallel lines with an oscillating mirror, or a terrestrial
// scanner turning on its tripods), each a beam of sub-rays across its divergence cast
// through ScanGeometry, their hits along the pulse merged into returns (first to last), every
// return with its truth: tree, species, class, the surface's normal.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/lidar/scan_geometry.h"
#include "sylva/model/terrain.h"
#include "sylva/scene/scene.h"

namespace sylva::lidar {

// One pulse as it leaves the scanner.
struct Pulse {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // unit
    double gps_time = 0.0;                   // seconds from the scan's start
    float scan_angle_deg = 0.0f;             // off nadir across the track (airborne), elevation (terrestrial)
    std::uint16_t source = 1;                // flight line or scanner position, from 1
    bool scan_direction = false;             // the mirror sweeps toward +across (airborne)
    bool edge = false;                       // the last pulse of a sweep (airborne)
};

// The pulses of a scan, each computed from its index alone (parallel and deterministic).
class PulsePattern {
public:
    // `area_min`/`area_max`: the xz rectangle an airborne or drone flight covers when the scene
    // gives none. Throws scene::SceneError naming the field when the pattern holds more than
    // kMaxPulses pulses.
    PulsePattern(const scene::SceneSpec::Lidar& spec, const model::Terrain& terrain, glm::vec2 area_min, glm::vec2 area_max);
    std::uint64_t size() const { return total_; }
    Pulse operator()(std::uint64_t i) const;
    // For /v1/estimate and the admission: the flight's lines and their length.
    std::uint32_t lines() const { return std::uint32_t(line_first_.size()); }
    float swath_m() const { return swath_; }
    float scan_rate_hz() const { return scan_rate_; }
    float flying_height_m() const { return fly_y_; }
    static constexpr std::uint64_t kMaxPulses = 50'000'000;

private:
    scene::SceneSpec::Lidar spec_;
    bool flight_ = true;
    std::uint64_t total_ = 0;
    // airborne and drone
    glm::vec3 along_{0.0f, 0.0f, -1.0f}, across_{1.0f, 0.0f, 0.0f};
    std::vector<std::uint64_t> line_first_;  // first pulse of each line
    std::vector<float> line_offset_;         // across the track, metres from the area's centre
    std::vector<double> line_start_time_;
    float along_min_ = 0.0f, along_max_ = 0.0f;
    glm::vec2 centre_{0.0f};
    float swath_ = 0.0f, scan_rate_ = 0.0f, fly_y_ = 0.0f;
    // terrestrial
    std::vector<glm::vec3> stations_;  // world positions
    std::uint64_t columns_ = 0, rows_ = 0;
};

// One return, in Sylva's world axes (x east, y up, −z north), metres.
struct ScanPoint {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f};  // the surface's, unit, facing the scanner
    double gps_time = 0.0;
    float scan_angle_deg = 0.0f;
    std::uint32_t tree = 0;           // tree index + 1 (0: ground)
    std::uint16_t species = 0;        // species index + 1 (0: none)
    std::uint16_t intensity = 0;      // 65535 · the return's share of the beam · reflectance · cos(incidence)
    std::uint16_t source = 1;         // flight line or scanner position
    std::uint8_t return_number = 1;   // 1 = first
    std::uint8_t returns = 1;         // of its pulse
    std::uint8_t classification = 0;  // ASPRS (or Sylva's user range: lidar.classification)
    SurfaceClass surface = SurfaceClass::None;
    bool scan_direction = false;
    bool edge = false;
};

struct ScanStats {
    std::uint64_t pulses = 0;
    std::uint64_t rays = 0;           // sub-rays cast
    std::uint64_t points = 0;         // returns written
    std::uint64_t ground_pulses = 0;  // pulses with a ground return
    double ground_energy = 0.0;       // mean share of a pulse's beam that reached the ground (the gap fraction it saw)
    GeometryStats geometry;
    double cast_ms = 0.0;  // casting and merging
    std::uint32_t sub_rays = 7;
};

struct Scan {
    std::vector<ScanPoint> points;  // pulse by pulse, nearest return first
    ScanStats stats;
};

// Sub-rays a pulse's footprint is sampled with (1 without divergence).
inline constexpr std::uint32_t kSubRays = 7;

// Casts every pulse of `pattern` through `geometry`. Deterministic: the same geometry and
// spec give the same points whatever the thread count.
Scan scan(const ScanGeometry& geometry, const model::Terrain& terrain, const PulsePattern& pattern, const scene::SceneSpec::Lidar& spec);

}  // namespace sylva::lidar
