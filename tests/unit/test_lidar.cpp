// The lidar block's defaults and refusals, the scanners' pulse patterns, the LAS 1.4 bytes and
// the GeoTIFF's header.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sylva/lidar/point_files.h"
#include "sylva/lidar/scan.h"
#include "sylva/scene/scene.h"

namespace sylva {
namespace {

scene::SceneSpec::Lidar lidar_of(const std::string& block) { return *scene::parse_scene(R"({"lidar": )" + block + "}").lidar; }

std::string refusal(const std::string& json) {
    try {
        scene::parse_scene(json);
    } catch (const scene::SceneError& e) {
        return e.issues().front().field + ": " + e.issues().front().message;
    }
    return "accepted";
}

TEST(LidarScene, DefaultsFollowTheScanner) {
    const auto air = lidar_of(R"({})");
    EXPECT_EQ(air.scanner, scene::Scanner::Airborne);
    EXPECT_EQ(air.altitude_m, 300.0f);
    EXPECT_EQ(air.pulse_rate_hz, 300000.0f);
    EXPECT_EQ(air.divergence_mrad, 0.5f);
    const auto drone = lidar_of(R"({"scanner": "drone"})");
    EXPECT_EQ(drone.altitude_m, 60.0f);
    EXPECT_EQ(drone.scan_angle_deg, 35.0f);
    const auto tls = lidar_of(R"({"scanner": "terrestrial"})");
    ASSERT_EQ(tls.positions.size(), 1u);
    EXPECT_EQ(tls.positions[0], glm::vec3(0.0f, 1.5f, 0.0f));
    EXPECT_EQ(tls.max_range_m, 150.0f);
    EXPECT_EQ(tls.min_elevation_deg, -45.0f);
    EXPECT_EQ(scene::parse_scene(R"({"seed": 9, "lidar": {}})").lidar->seed, 9u);
}

TEST(LidarScene, RefusalsNameTheirField) {
    EXPECT_EQ(refusal(R"({"lidar": {"scanner": "terrestrial", "altitude_m": 100}})").substr(0, 17), "/lidar/altitude_m");
    EXPECT_EQ(refusal(R"({"lidar": {"positions": [[0, 1, 0]]}})").substr(0, 16), "/lidar/positions");
    EXPECT_EQ(refusal(R"({"lidar": {"altitude_m": 400, "max_range_m": 300}})").substr(0, 18), "/lidar/max_range_m");
    EXPECT_EQ(refusal(R"({"lidar": {"scanner": "terrestrial", "elevation_deg": [10, 0]}})").substr(0, 20), "/lidar/elevation_deg");
    EXPECT_EQ(refusal(R"({"lidar": {}, "output": {"format": "png"}})"),
              "/output/format: a scene with lidar answers its scan: las, ply or tar, not png");
    EXPECT_EQ(refusal(R"({"output": {"format": "las"}})"), "/lidar: las output is a LiDAR scan: give the scene a lidar block");
    EXPECT_EQ(refusal(R"({"lidar": {"scanner": "sonar"}})").substr(0, 14), "/lidar/scanner");
}

TEST(LidarPattern, AFlightCoversItsAreaInLines) {
    auto l = lidar_of(R"({"altitude_m": 100, "speed_mps": 10, "scan_angle_deg": 20, "pulse_rate_hz": 20000})");
    const model::Terrain flat;
    const lidar::PulsePattern p(l, flat, {-60.0f, -40.0f}, {60.0f, 40.0f});
    const float swath = 200.0f * std::tan(glm::radians(20.0f));
    EXPECT_NEAR(p.swath_m(), swath, 1e-3f);
    EXPECT_EQ(p.lines(), std::uint32_t(std::ceil(120.0f / (0.7f * swath))));  // lines along z (heading 0), 30 % side overlap
    EXPECT_EQ(p.size(), std::uint64_t(p.lines()) * std::uint64_t(80.0 / 10.0 * 20000.0));
    EXPECT_NEAR(p.scan_rate_hz(), std::sqrt(20000.0f * 10.0f / swath), 1e-3f);
    float lo = 1e9f, hi = -1e9f;
    for (std::uint64_t i = 0; i < p.size(); i += 7) {
        const lidar::Pulse q = p(i);
        EXPECT_NEAR(q.origin.y, 100.0f, 1e-4f);
        EXPECT_NEAR(glm::length(q.direction), 1.0f, 1e-5f);
        EXPECT_LE(std::abs(q.scan_angle_deg), 20.0001f);
        EXPECT_NEAR(std::atan2(glm::length(glm::vec2(q.direction.x, q.direction.z)), -q.direction.y),
                    glm::radians(std::abs(q.scan_angle_deg)), 1e-4f);
        EXPECT_GE(q.origin.z, -40.001f);
        EXPECT_LE(q.origin.z, 40.001f);
        lo = std::min(lo, q.origin.x + q.origin.y * q.direction.x / -q.direction.y);
        hi = std::max(hi, q.origin.x + q.origin.y * q.direction.x / -q.direction.y);
    }
    EXPECT_LT(lo, -60.0f) << "the swaths cover the area's west edge";
    EXPECT_GT(hi, 60.0f) << "and its east edge";
    EXPECT_GT(p(p.size() - 1).gps_time, p(0).gps_time);
    // Too many pulses: refused, naming what to lower.
    l.pulse_rate_hz = 2000000.0f;
    l.speed_mps = 0.5f;
    EXPECT_THROW(lidar::PulsePattern(l, flat, {-2000.0f, -2000.0f}, {2000.0f, 2000.0f}), scene::SceneError);
}

TEST(LidarPattern, ATerrestrialScannerTurnsAFullCircle) {
    const auto l = lidar_of(R"({"scanner": "terrestrial", "positions": [[0, 1.5, 0], [5, 2, 5]], "horizontal_step_deg": 1,
                                "vertical_step_deg": 1, "elevation_deg": [-10, 30]})");
    const lidar::PulsePattern p(l, model::Terrain(), {}, {});
    EXPECT_EQ(p.size(), 2u * 360u * 41u);
    const lidar::Pulse first = p(0), up = p(40), second = p(360u * 41u);
    EXPECT_NEAR(first.scan_angle_deg, -10.0f, 1e-4f);
    EXPECT_NEAR(up.scan_angle_deg, 30.0f, 1e-4f);
    EXPECT_NEAR(first.direction.z, -std::cos(glm::radians(10.0f)), 1e-5f) << "azimuth 0 looks north (−z)";
    EXPECT_EQ(second.origin, glm::vec3(5.0f, 2.0f, 5.0f));
    EXPECT_EQ(second.source, 2);
}

lidar::Scan two_points() {
    lidar::Scan s;
    lidar::ScanPoint a;
    a.position = {1.2345f, 2.5f, -3.25f};
    a.normal = {0.0f, 1.0f, 0.0f};
    a.intensity = 1234;
    a.return_number = 1;
    a.returns = 2;
    a.classification = 5;
    a.tree = 7;
    a.species = 3;
    a.surface = lidar::SurfaceClass::Foliage;
    a.gps_time = 1.5;
    a.scan_angle_deg = -12.0f;
    lidar::ScanPoint b = a;
    b.return_number = 2;
    b.position = {-4.0f, 0.0f, 8.0f};
    b.classification = 2;
    b.tree = 0;
    b.surface = lidar::SurfaceClass::Ground;
    s.points = {a, b};
    return s;
}

template <class T>
T at(const std::vector<unsigned char>& b, std::size_t off) {
    T v;
    std::memcpy(&v, b.data() + off, sizeof(T));
    return v;
}

TEST(LidarFiles, LasHeaderAndRecordsFollowTheSpecification) {
    const auto b = lidar::write_las(two_points(), "Sylva test");
    ASSERT_GE(b.size(), 375u);
    EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "LASF");
    EXPECT_EQ(b[24], 1);
    EXPECT_EQ(b[25], 4);
    EXPECT_EQ(at<std::uint16_t>(b, 94), 375);
    const auto offset = at<std::uint32_t>(b, 96);
    EXPECT_EQ(at<std::uint32_t>(b, 100), 2u) << "the Extra Bytes and WKT VLRs";
    EXPECT_EQ(b[104], 6);
    EXPECT_EQ(at<std::uint16_t>(b, 105), lidar::kLasRecordBytes);
    EXPECT_EQ(at<std::uint64_t>(b, 247), 2u);
    EXPECT_EQ(at<std::uint64_t>(b, 255), 1u);
    EXPECT_EQ(at<std::uint64_t>(b, 263), 1u);
    EXPECT_EQ(b.size(), offset + 2u * lidar::kLasRecordBytes);
    // Point 0: LAS x = x, y = −z, z = y, in millimetres from the offsets.
    const double sx = at<double>(b, 131), ox = at<double>(b, 155), oy = at<double>(b, 163), oz = at<double>(b, 171);
    EXPECT_EQ(sx, 0.001);
    EXPECT_NEAR(at<std::int32_t>(b, offset) * sx + ox, 1.2345, 0.0006);
    EXPECT_NEAR(at<std::int32_t>(b, offset + 4) * sx + oy, 3.25, 0.0006);
    EXPECT_NEAR(at<std::int32_t>(b, offset + 8) * sx + oz, 2.5, 0.0006);
    EXPECT_EQ(at<std::uint16_t>(b, offset + 12), 1234);
    EXPECT_EQ(b[offset + 14], 1 | (2 << 4));
    EXPECT_EQ(b[offset + 16], 5);
    EXPECT_EQ(at<std::int16_t>(b, offset + 18), -2000);
    EXPECT_EQ(at<double>(b, offset + 22), 1.5);
    EXPECT_EQ(at<std::uint32_t>(b, offset + 30), 7u);
    EXPECT_EQ(at<std::uint16_t>(b, offset + 34), 3);
    EXPECT_EQ(b[offset + 36], 4);
    EXPECT_EQ(at<float>(b, offset + 45), 1.0f) << "the normal's z is Sylva's y";
    // The Extra Bytes VLR names its six dimensions.
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()) + 375 + 2, 9), "LASF_Spec");
    EXPECT_EQ(at<std::uint16_t>(b, 375 + 18), 4);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()) + 375 + 54 + 4), "tree_id");
}

TEST(LidarFiles, GeoTiffIsALittleEndianTiff) {
    lidar::Raster r;
    r.width = 5;
    r.height = 3;
    r.cell_m = 0.5f;
    r.origin = {-10.0f, -20.0f};
    for (int i = 0; i < 15; ++i) r.values.push_back(float(i) * 0.25f);
    const auto bytes = lidar::write_geotiff(r, "test");
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), std::string("II*\0", 4));
    // Its pixels and GeoTIFF tags are read by Pillow in tests/lidar/check_scan_files.py (CHM = DSM − DTM, the
    // cell size, the tie point, the GeoKeys): an independent reader, and no OpenImageIO here, whose
    // process-wide tables ThreadSanitizer cannot see synchronised.
}

}  // namespace
}  // namespace sylva
