// The posed forest in Embree's scenes: skinned wood, instanced leaf clouds with their alpha
// test, the terrain with its skirts (see scan_geometry.h).
#include "sylva/lidar/scan_geometry.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

namespace sylva::lidar {

float reflectance(SurfaceClass c) {
    switch (c) {
        case SurfaceClass::Ground: return 0.25f;
        case SurfaceClass::Trunk:
        case SurfaceClass::Branch: return 0.35f;
        case SurfaceClass::Foliage: return 0.45f;
        case SurfaceClass::None: break;
    }
    return 0.0f;
}

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Beyond the terrain's grid its edge heights continue this far (the ground pass's plain).
constexpr float kSkirtM = 20000.0f;
// The leaf texture's alpha test (as the leaves' shader and Foliage::unit_leaf_area).
constexpr std::uint8_t kAlphaCut = 128;

std::uint64_t mesh_triangles(const model::Element& e) { return 2ull * e.mesh.quads.size(); }
}  // namespace

struct ScanGeometry::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    RTCScene cloud_scene = nullptr;
    std::string error;

    // Wood: every record's triangles in record order; first_triangle[r] is record r's first.
    std::vector<float> wood_vertices;  // xyz, padded for Embree's 16-byte loads
    std::vector<std::uint32_t> wood_indices;
    std::vector<std::uint32_t> first_triangle;
    std::vector<std::uint32_t> record_meta;  // InstanceData::tree_species

    // Leaf clouds: the one mesh (unit size), and per cloud its tree, species and leaf layer.
    std::vector<float> cloud_vertices;
    std::vector<std::uint32_t> cloud_indices;
    std::vector<glm::vec2> cloud_uvs;
    std::vector<std::uint32_t> cloud_meta;  // FoliageData::tree_species
    std::vector<std::uint8_t> cloud_layer;
    std::vector<float> cloud_yaw;
    const std::uint8_t* leaf_rgba = nullptr;
    std::uint32_t leaf_size = 0;

    std::vector<float> ground_vertices;
    std::vector<std::uint32_t> ground_indices;

    unsigned ground_geom = RTC_INVALID_GEOMETRY_ID, wood_geom = RTC_INVALID_GEOMETRY_ID;
    unsigned first_cloud_geom = 0;
    GeometryStats stats;

    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (cloud_scene) rtcReleaseScene(cloud_scene);
        if (device) rtcReleaseDevice(device);
    }
    void check(const char* what) const {
        if (!error.empty()) throw std::runtime_error(std::string("Embree: ") + what + ": " + error);
        const RTCError e = rtcGetDeviceError(device);
        if (e != RTC_ERROR_NONE)
            throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(int(e)) + ")");
    }
    unsigned attach_triangles(RTCScene into, const std::vector<float>& v, const std::vector<std::uint32_t>& idx) {
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Morton-code BVHs: 2.3× faster to build than the default's binned SAH for 10 % slower
        // rays (500 trees: 2.2 against 5.1 s to build, 1.44 against 1.32 s to cast 2.9 M rays).
        rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_LOW);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, v.data(), 0, 3 * sizeof(float), (v.size() - 1) / 3);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, idx.data(), 0, 3 * sizeof(std::uint32_t), idx.size() / 3);
        if (into == cloud_scene) {
            rtcSetGeometryUserData(g, this);
            rtcSetGeometryIntersectFilterFunction(g, &alpha_filter);
        }
        rtcCommitGeometry(g);
        const unsigned id = rtcAttachGeometry(into, g);
        rtcReleaseGeometry(g);
        return id;
    }
    glm::vec3 vertex(const std::vector<float>& v, std::uint32_t i) const { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }
    glm::vec3 triangle_normal(const std::vector<float>& v, const std::vector<std::uint32_t>& idx, std::uint32_t prim) const {
        const glm::vec3 a = vertex(v, idx[3 * prim]), b = vertex(v, idx[3 * prim + 1]), c = vertex(v, idx[3 * prim + 2]);
        return glm::cross(b - a, c - a);
    }
    bool opaque(std::uint32_t cloud, std::uint32_t prim, float u, float v) const {
        if (!leaf_rgba || cloud >= cloud_layer.size()) return true;
        const glm::vec2 uv = (1.0f - u - v) * cloud_uvs[cloud_indices[3 * prim]] + u * cloud_uvs[cloud_indices[3 * prim + 1]] +
                             v * cloud_uvs[cloud_indices[3 * prim + 2]];
        const auto n = static_cast<float>(leaf_size);
        const auto x = static_cast<std::uint32_t>(std::clamp(uv.x * n, 0.0f, n - 1.0f));
        const auto y = static_cast<std::uint32_t>(std::clamp(uv.y * n, 0.0f, n - 1.0f));
        const std::size_t texel = (std::size_t(cloud_layer[cloud]) * leaf_size + y) * leaf_size + x;
        return leaf_rgba[4 * texel + 3] >= kAlphaCut;
    }
    static void alpha_filter(const RTCFilterFunctionNArguments* args) {
        const auto* self = static_cast<const Impl*>(args->geometryUserPtr);
        for (unsigned i = 0; i < args->N; ++i) {
            if (!args->valid[i]) continue;
            const unsigned inst = RTCHitN_instID(args->hit, args->N, i, 0);
            const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
            const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
            if (!self->opaque(inst - self->first_cloud_geom, prim, u, v)) args->valid[i] = 0;
        }
    }
};

std::uint64_t ScanGeometry::wood_triangles(const model::ElementSet& elements, const model::FrameInstances& frame) {
    std::uint64_t n = 0;
    const auto& ranges = frame.ranges();
    for (std::size_t e = 0; e < ranges.size(); ++e) n += std::uint64_t(ranges[e].count) * mesh_triangles(elements[e]);
    return n;
}

ScanGeometry::ScanGeometry(const model::ElementSet& elements, const model::SpeciesLibrary& species, const model::Foliage* foliage,
                           const model::FrameInstances& frame, const model::Terrain& terrain)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    const std::uint64_t wood = wood_triangles(elements, frame);
    if (wood > kMaxWoodTriangles)
        throw std::length_error("the forest's elements skin to " + std::to_string(wood) + " triangles, more than the " +
                                std::to_string(kMaxWoodTriangles) + " one scan holds");
    m.device = rtcNewDevice(nullptr);
    if (!m.device) throw std::runtime_error("Embree: no device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(
        m.device, [](void* user, RTCError, const char* message) { static_cast<Impl*>(user)->error = message ? message : "?"; }, &m);

    // The wood: each record's element mesh skinned as skinning.glsl does it.
    auto t0 = Clock::now();
    const auto& records = frame.instances();
    const auto& palette = frame.palette();
    const auto& ranges = frame.ranges();
    std::vector<std::uint32_t> element_of(records.size(), 0);
    for (std::size_t e = 0; e < ranges.size(); ++e)
        for (std::uint32_t r = ranges[e].first; r < ranges[e].first + ranges[e].count; ++r) element_of[r] = static_cast<std::uint32_t>(e);
    std::vector<std::uint32_t> first_vertex(records.size() + 1, 0);
    m.first_triangle.assign(records.size() + 1, 0);
    m.record_meta.resize(records.size());
    for (std::size_t r = 0; r < records.size(); ++r) {
        const model::Element& el = elements[element_of[r]];
        first_vertex[r + 1] = first_vertex[r] + static_cast<std::uint32_t>(el.mesh.positions.size());
        m.first_triangle[r + 1] = m.first_triangle[r] + static_cast<std::uint32_t>(mesh_triangles(el));
        m.record_meta[r] = records[r].tree_species;
    }
    m.wood_vertices.assign(3ull * first_vertex.back() + 1, 0.0f);
    m.wood_indices.resize(3ull * m.first_triangle.back());
    const auto n_records = static_cast<std::int64_t>(records.size());
#pragma omp parallel for schedule(dynamic, 256)
    for (std::int64_t ri = 0; ri < n_records; ++ri) {
        const auto r = std::size_t(ri);
        const model::InstanceData& d = records[r];
        const model::ElementMesh& mesh = elements[element_of[r]].mesh;
        float* out = m.wood_vertices.data() + 3ull * first_vertex[r];
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            const glm::vec3 p(mesh.positions[v].x, mesh.positions[v].y * d.stretch, mesh.positions[v].z);
            glm::vec3 sp(0.0f);
            for (int k = 0; k < 4; ++k) {
                const float w = mesh.weights[v][k];
                if (w <= 0.0f) continue;
                const model::JointPose& j = palette[d.palette + mesh.joints[v][k]];
                const glm::quat q(j.rotation.w, j.rotation.x, j.rotation.y, j.rotation.z);
                sp += w * (q * p + glm::vec3(j.translation));
            }
            const glm::vec4 h(sp, 1.0f);
            out[3 * v] = glm::dot(d.rows[0], h);
            out[3 * v + 1] = glm::dot(d.rows[1], h);
            out[3 * v + 2] = glm::dot(d.rows[2], h);
        }
        std::uint32_t* idx = m.wood_indices.data() + 3ull * m.first_triangle[r];
        const std::uint32_t base = first_vertex[r];
        for (const auto& q : mesh.quads) {
            const std::uint32_t tri[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
            for (const std::uint32_t i : tri) *idx++ = base + i;
        }
    }
    m.stats.wood_triangles = m.first_triangle.back();
    m.stats.skin_ms = ms_since(t0);

    // The terrain: its grid with a ring of skirt samples kSkirtM beyond each edge.
    {
        const bool flat = terrain.flat();
        const std::uint32_t nx = flat ? 1 : terrain.nx(), nz = flat ? 1 : terrain.nz();
        const float cell = terrain.cell();
        const glm::vec2 o = flat ? glm::vec2(0.0f) : terrain.origin();
        const auto coord = [&](std::uint32_t i, std::uint32_t n, float origin) {
            if (i == 0) return origin - kSkirtM;
            if (i == n + 1) return origin + float(n - 1) * cell + kSkirtM;
            return origin + float(i - 1) * cell;
        };
        const std::uint32_t gx = nx + 2, gz = nz + 2;
        m.ground_vertices.assign(3ull * gx * gz + 1, 0.0f);
        for (std::uint32_t k = 0; k < gz; ++k)
            for (std::uint32_t i = 0; i < gx; ++i) {
                float* v = &m.ground_vertices[3ull * (std::size_t(k) * gx + i)];
                v[0] = coord(i, nx, o.x);
                v[2] = coord(k, nz, o.y);
                const std::uint32_t si = std::clamp<std::uint32_t>(i, 1, nx) - 1, sk = std::clamp<std::uint32_t>(k, 1, nz) - 1;
                v[1] = flat ? 0.0f : terrain.heights()[std::size_t(sk) * nx + si];
            }
        for (std::uint32_t k = 0; k + 1 < gz; ++k)
            for (std::uint32_t i = 0; i + 1 < gx; ++i) {
                const std::uint32_t a = k * gx + i, b = a + 1, c = a + gx + 1, d = a + gx;  // split (i, k)–(i+1, k+1)
                for (const std::uint32_t v : {a, c, b, a, d, c}) m.ground_indices.push_back(v);
            }
        m.stats.ground_triangles = m.ground_indices.size() / 3;
    }

    // Leaf clouds: the mesh once, an instance a cloud at centre + rotate_y(p, variant·90°)·radius.
    const auto& clouds = frame.foliage();
    if (foliage && !foliage->cloud.positions.empty() && !clouds.empty()) {
        const model::LeafCloud& c = foliage->cloud;
        m.cloud_vertices.resize(3 * c.positions.size() + 1, 0.0f);
        for (std::size_t i = 0; i < c.positions.size(); ++i)
            for (int a = 0; a < 3; ++a) m.cloud_vertices[3 * i + std::size_t(a)] = c.positions[i][a];
        m.cloud_indices = c.indices;
        m.cloud_uvs = c.uvs;
        if (!foliage->texture_rgba8.empty() && foliage->texture_size > 0) {
            m.leaf_rgba = foliage->texture_rgba8.data();
            m.leaf_size = foliage->texture_size;
        }
        std::vector<std::uint8_t> species_layer(species.species().size(), 0);
        for (std::size_t s = 0; s < species_layer.size(); ++s)
            species_layer[s] = static_cast<std::uint8_t>(std::max(0, foliage->find(species.species()[s].leaf)));
        m.cloud_scene = rtcNewScene(m.device);
        m.attach_triangles(m.cloud_scene, m.cloud_vertices, m.cloud_indices);
        rtcCommitScene(m.cloud_scene);
        m.check("the leaf cloud");
        m.cloud_meta.resize(clouds.size());
        m.cloud_layer.resize(clouds.size());
        m.cloud_yaw.resize(clouds.size());
        for (std::size_t i = 0; i < clouds.size(); ++i) {
            m.cloud_meta[i] = clouds[i].tree_species;
            const std::uint32_t sp = clouds[i].tree_species >> 24;
            m.cloud_layer[i] = sp < species_layer.size() ? species_layer[sp] : 0;
            m.cloud_yaw[i] = float(clouds[i].variant % model::kFoliageYawVariants) * 1.5707963f;
        }
        m.stats.clouds = clouds.size();
        m.stats.cloud_triangles = m.cloud_indices.size() / 3;
    }

    t0 = Clock::now();
    m.scene = rtcNewScene(m.device);
    rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_LOW);
    m.ground_geom = m.attach_triangles(m.scene, m.ground_vertices, m.ground_indices);
    if (!m.wood_indices.empty()) m.wood_geom = m.attach_triangles(m.scene, m.wood_vertices, m.wood_indices);
    m.first_cloud_geom = m.wood_geom == RTC_INVALID_GEOMETRY_ID ? m.ground_geom + 1 : m.wood_geom + 1;
    if (m.cloud_scene)
        for (std::size_t i = 0; i < clouds.size(); ++i) {
            const glm::vec4 cr = clouds[i].centre_radius;
            const float cs = std::cos(m.cloud_yaw[i]) * cr.w, sn = std::sin(m.cloud_yaw[i]) * cr.w;
            // rotate_y: (c·x + s·z, y, −s·x + c·z); column-major 3×4: columns x, y, z, translation.
            const float xfm[12] = {cs, 0.0f, -sn, 0.0f, cr.w, 0.0f, sn, 0.0f, cs, cr.x, cr.y, cr.z};
            RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(g, m.cloud_scene);
            rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
            rtcCommitGeometry(g);
            const unsigned id = rtcAttachGeometry(m.scene, g);
            rtcReleaseGeometry(g);
            if (id != m.first_cloud_geom + i) throw std::runtime_error("Embree: instance ids are not consecutive");
        }
    rtcCommitScene(m.scene);
    m.check("building the forest's scene");
    m.stats.build_ms = ms_since(t0);
    m.stats.bytes = (m.wood_vertices.size() + m.ground_vertices.size()) * sizeof(float) +
                    (m.wood_indices.size() + m.ground_indices.size()) * sizeof(std::uint32_t);
}

ScanGeometry::~ScanGeometry() = default;

const GeometryStats& ScanGeometry::stats() const { return impl_->stats; }

bool ScanGeometry::intersect(const glm::vec3& origin, const glm::vec3& dir, float t_max, Surface& out) const {
    const Impl& m = *impl_;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = origin.x;
    rh.ray.org_y = origin.y;
    rh.ray.org_z = origin.z;
    rh.ray.dir_x = dir.x;
    rh.ray.dir_y = dir.y;
    rh.ray.dir_z = dir.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = t_max;
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m.scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    out.t = rh.ray.tfar;
    glm::vec3 n(0.0f);
    if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {
        const std::uint32_t cloud = rh.hit.instID[0] - m.first_cloud_geom;
        const glm::vec3 local = m.triangle_normal(m.cloud_vertices, m.cloud_indices, rh.hit.primID);
        const float a = m.cloud_yaw[cloud], c = std::cos(a), s = std::sin(a);
        n = {c * local.x + s * local.z, local.y, -s * local.x + c * local.z};
        out.tree = m.cloud_meta[cloud] & model::kTreeIndexMask;
        out.species = (m.cloud_meta[cloud] >> 24) + 1;
        out.surface = SurfaceClass::Foliage;
    } else if (rh.hit.geomID == m.wood_geom) {
        n = m.triangle_normal(m.wood_vertices, m.wood_indices, rh.hit.primID);
        const auto it = std::upper_bound(m.first_triangle.begin(), m.first_triangle.end(), rh.hit.primID);
        const std::uint32_t meta = m.record_meta[std::size_t(it - m.first_triangle.begin()) - 1];
        out.tree = meta & model::kTreeIndexMask;
        out.species = (meta >> 24) + 1;
        out.surface = (meta & model::kTrunkBit) ? SurfaceClass::Trunk : SurfaceClass::Branch;
    } else {
        n = m.triangle_normal(m.ground_vertices, m.ground_indices, rh.hit.primID);
        out.tree = 0;
        out.species = 0;
        out.surface = SurfaceClass::Ground;
    }
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : -dir;
    out.normal = glm::dot(n, dir) > 0.0f ? -n : n;
    return true;
}

}  // namespace sylva::lidar
