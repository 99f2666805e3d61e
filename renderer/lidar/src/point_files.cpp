// LAS 1.4 and PLY writers (see point_files.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "sylva/lidar/point_files.h"

namespace sylva::lidar {

namespace {
// Little-endian appends.
struct Bytes {
    std::vector<unsigned char>& out;
    template <class T>
    void put(T v) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        out.insert(out.end(), b, b + sizeof(T));
    }
    void text(const std::string& s, std::size_t n) {  // fixed-width, NUL-padded
        for (std::size_t i = 0; i < n; ++i) out.push_back(i < s.size() ? static_cast<unsigned char>(s[i]) : 0);
    }
    void zeros(std::size_t n) { out.insert(out.end(), n, 0); }
};
static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559);

// LAS axes from Sylva's: x east, y north (−z), z up.
glm::dvec3 las_axes(const glm::vec3& p) { return {p.x, -p.z, p.y}; }

struct ExtraByte {
    const char* name;
    std::uint8_t type;  // LAS 1.4 R15 Table 24: 1 uchar, 3 ushort, 5 ulong, 9 float
    const char* description;
};
constexpr ExtraByte kExtraBytes[] = {
    {"tree_id", 5, "tree index + 1 (0: ground)"},
    {"species", 3, "species index + 1 (0: none)"},
    {"sylva_class", 1, "1 ground 2 trunk 3 branch 4 foliage"},
    {"normal_x", 9, "surface normal, east"},
    {"normal_y", 9, "surface normal, north"},
    {"normal_z", 9, "surface normal, up"},
};
constexpr const char* kLocalWkt =
    "LOCAL_CS[\"Sylva scene metres (x east, y north = scene -z, z up)\",LOCAL_DATUM[\"Sylva scene origin\",0],"
    "UNIT[\"metre\",1],AXIS[\"X\",EAST],AXIS[\"Y\",NORTH],AXIS[\"Z\",UP]]";

void vlr_header(Bytes& b, const char* user, std::uint16_t record, std::size_t length, const char* description) {
    b.put<std::uint16_t>(0);
    b.text(user, 16);
    b.put<std::uint16_t>(record);
    b.put<std::uint16_t>(static_cast<std::uint16_t>(length));
    b.text(description, 32);
}

glm::u8vec3 tree_colour(std::uint32_t tree) {
    if (tree == 0) return {150, 130, 105};
    // Golden-ratio hues, full saturation, bright.
    const float h = std::fmod(float(tree) * 0.61803398875f, 1.0f) * 6.0f;
    const float x = 1.0f - std::abs(std::fmod(h, 2.0f) - 1.0f);
    glm::vec3 c = h < 1   ? glm::vec3(1, x, 0)
                  : h < 2 ? glm::vec3(x, 1, 0)
                  : h < 3 ? glm::vec3(0, 1, x)
                  : h < 4 ? glm::vec3(0, x, 1)
                  : h < 5 ? glm::vec3(x, 0, 1)
                          : glm::vec3(1, 0, x);
    c = 0.25f + 0.75f * c;
    return glm::u8vec3(glm::round(c * 255.0f));
}
}  // namespace

std::vector<unsigned char> write_las(const Scan& scan, const std::string& software, std::uint16_t day, std::uint16_t year) {
    const auto& pts = scan.points;
    glm::dvec3 lo(0.0), hi(0.0);
    if (!pts.empty()) {
        lo = glm::dvec3(std::numeric_limits<double>::max());
        hi = glm::dvec3(std::numeric_limits<double>::lowest());
        for (const auto& p : pts) {
            const glm::dvec3 q = las_axes(p.position);
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
    }
    const glm::dvec3 offset = glm::floor(lo);
    if (glm::any(glm::greaterThan((hi - offset) / kLasScale, glm::dvec3(2147483647.0))))
        throw std::length_error("the scan spans more than 2 147 km at millimetres");
    std::array<std::uint64_t, 15> by_return{};
    for (const auto& p : pts) ++by_return[std::min<std::size_t>(14, p.return_number - 1u)];

    const std::size_t n_extra = std::size(kExtraBytes);
    const std::size_t wkt_len = std::strlen(kLocalWkt) + 1;
    const std::size_t vlrs = 54 + 192 * n_extra + 54 + wkt_len;
    const std::size_t header = 375;
    std::vector<unsigned char> out;
    out.reserve(header + vlrs + pts.size() * kLasRecordBytes);
    Bytes b{out};
    b.text("LASF", 4);
    b.put<std::uint16_t>(0);        // file source id
    b.put<std::uint16_t>(1u << 4);  // global encoding: WKT (GPS week time: seconds from the scan's start)
    b.zeros(16);                    // project GUID
    b.put<std::uint8_t>(1);
    b.put<std::uint8_t>(4);
    b.text("Sylva", 32);
    b.text(software, 32);
    b.put<std::uint16_t>(day);
    b.put<std::uint16_t>(year);
    b.put<std::uint16_t>(static_cast<std::uint16_t>(header));
    b.put<std::uint32_t>(static_cast<std::uint32_t>(header + vlrs));
    b.put<std::uint32_t>(2);  // VLRs
    b.put<std::uint8_t>(6);
    b.put<std::uint16_t>(kLasRecordBytes);
    b.zeros(4 + 20);  // legacy counts: 0 for point format 6
    for (int a = 0; a < 3; ++a) b.put<double>(kLasScale);
    for (int a = 0; a < 3; ++a) b.put<double>(offset[a]);
    for (int a = 0; a < 3; ++a) {
        b.put<double>(hi[a]);
        b.put<double>(lo[a]);
    }
    b.put<std::uint64_t>(0);  // waveform
    b.put<std::uint64_t>(0);  // first EVLR
    b.put<std::uint32_t>(0);
    b.put<std::uint64_t>(pts.size());
    for (const auto c : by_return) b.put<std::uint64_t>(c);
    if (out.size() != header) throw std::logic_error("LAS header size");

    vlr_header(b, "LASF_Spec", 4, 192 * n_extra, "Sylva per-point truth");
    for (const auto& e : kExtraBytes) {
        b.zeros(2);
        b.put<std::uint8_t>(e.type);
        b.put<std::uint8_t>(0);  // options: no no_data, min, max, scale, offset
        b.text(e.name, 32);
        b.zeros(4 + 24 * 3 + 24 + 24);  // unused, no_data, min, max, scale, offset
        b.text(e.description, 32);
    }
    vlr_header(b, "LASF_Projection", 2112, wkt_len, "OGC WKT: Sylva local metres");
    b.text(kLocalWkt, wkt_len);

    for (const auto& p : pts) {
        const glm::dvec3 q = las_axes(p.position);
        for (int a = 0; a < 3; ++a) b.put<std::int32_t>(static_cast<std::int32_t>(std::llround((q[a] - offset[a]) / kLasScale)));
        b.put<std::uint16_t>(p.intensity);
        b.put<std::uint8_t>(static_cast<std::uint8_t>((p.return_number & 15u) | ((p.returns & 15u) << 4)));
        b.put<std::uint8_t>(static_cast<std::uint8_t>((p.scan_direction ? 0x40u : 0u) | (p.edge ? 0x80u : 0u)));
        b.put<std::uint8_t>(p.classification);
        b.put<std::uint8_t>(0);
        b.put<std::int16_t>(static_cast<std::int16_t>(std::clamp(std::lround(p.scan_angle_deg / 0.006f), -30000l, 30000l)));
        b.put<std::uint16_t>(p.source);
        b.put<double>(p.gps_time);
        b.put<std::uint32_t>(p.tree);
        b.put<std::uint16_t>(p.species);
        b.put<std::uint8_t>(static_cast<std::uint8_t>(p.surface));
        const glm::dvec3 n = las_axes(p.normal);
        for (int a = 0; a < 3; ++a) b.put<float>(static_cast<float>(n[a]));
    }
    return out;
}

std::vector<unsigned char> write_ply(const Scan& scan) {
    const auto& pts = scan.points;
    const std::string header =
        "ply\nformat binary_little_endian 1.0\ncomment Sylva LiDAR scan: x east, y north, z up, metres\n"
        "element vertex " +
        std::to_string(pts.size()) +
        "\nproperty float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property ushort intensity\nproperty uchar return_number\nproperty uchar number_of_returns\n"
        "property uchar classification\nproperty uint tree_id\nproperty ushort species\nproperty uchar sylva_class\n"
        "property double gps_time\nend_header\n";
    std::vector<unsigned char> out(header.begin(), header.end());
    out.reserve(out.size() + pts.size() * 50);
    Bytes b{out};
    for (const auto& p : pts) {
        const glm::dvec3 q = las_axes(p.position), n = las_axes(p.normal);
        for (int a = 0; a < 3; ++a) b.put<float>(static_cast<float>(q[a]));
        for (int a = 0; a < 3; ++a) b.put<float>(static_cast<float>(n[a]));
        const glm::u8vec3 c = tree_colour(p.tree);
        for (int a = 0; a < 3; ++a) b.put<std::uint8_t>(c[a]);
        b.put<std::uint16_t>(p.intensity);
        b.put<std::uint8_t>(p.return_number);
        b.put<std::uint8_t>(p.returns);
        b.put<std::uint8_t>(p.classification);
        b.put<std::uint32_t>(p.tree);
        b.put<std::uint16_t>(p.species);
        b.put<std::uint8_t>(static_cast<std::uint8_t>(p.surface));
        b.put<double>(p.gps_time);
    }
    return out;
}

}  // namespace sylva::lidar
