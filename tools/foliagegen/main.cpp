// sylva-foliagegen OUT_DIR   writes the leaf cloud (method §6) into OUT_DIR:
//   leafcloud.gltf + leafcloud.bin   a cluster of alpha-tested leaf quads in a unit sphere
//   leaf.png                         the leaf texture (RGBA, sRGB): a real leaf shape with a
//                                    midrib, side veins and colour variation; alpha = shape
// Deterministic: the committed files are byte-for-byte what this program writes.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <OpenImageIO/imageio.h>

#include "sylva/model/prng.h"
#include "sylva/texture/colour.h"

namespace {

constexpr int kLeaves = 150;
constexpr float kLeafLength = 0.30f;  // in cloud radii
constexpr int kTexture = 128;

// The leaf texture: the blade along +v (stem at v = 0, tip at v = 1).
bool write_leaf(const std::string& file) {
    sylva::model::Pcg32 rng(7, 0x6c656166);  // "leaf"
    // Smooth colour variation: a few random blotches.
    struct Blotch { float x, y, r, amount; };
    std::vector<Blotch> blotches;
    for (int i = 0; i < 12; ++i)
        blotches.push_back({rng.uniform(-0.4f, 0.4f), rng.uniform(0.1f, 0.95f), rng.uniform(0.08f, 0.2f), rng.uniform(-0.25f, 0.3f)});
    std::vector<unsigned char> px(std::size_t(kTexture) * kTexture * 4);
    for (int y = 0; y < kTexture; ++y)
        for (int x = 0; x < kTexture; ++x) {
            // u across in [−0.5, 0.5], v along in [0, 1] (image row 0 is the tip).
            const float u = (float(x) + 0.5f) / kTexture - 0.5f;
            const float v = 1.0f - (float(y) + 0.5f) / kTexture;
            const float t = (v - 0.12f) / 0.86f;  // blade from v = 0.12 to 0.98
            float half_width = 0.0f;
            if (t > 0.0f && t < 1.0f) half_width = 0.44f * std::pow(std::sin(3.14159265f * std::pow(t, 0.8f)), 0.9f);
            const bool stem = v <= 0.14f && std::abs(u) < 0.025f;
            const float edge = half_width - std::abs(u);
            float alpha = stem ? 1.0f : std::clamp(edge * kTexture * 0.7f + 0.5f, 0.0f, 1.0f);
            // Veins: the midrib and side veins running out toward the tip.
            const float mid = std::exp(-std::pow(u / 0.018f, 2.0f));
            const float side_phase = (v - 1.6f * std::abs(u)) * 11.0f;
            const float side = std::exp(-std::pow((side_phase - std::round(side_phase)) / 0.09f, 2.0f)) *
                               std::clamp(1.0f - std::abs(u) / std::max(half_width, 1e-3f), 0.0f, 1.0f) * (t > 0.05f ? 1.0f : 0.0f);
            float shade = 0.52f;
            for (const auto& b : blotches) {
                const float d = std::hypot(u - b.x, v - b.y) / b.r;
                shade += b.amount * 0.3f * std::exp(-d * d);
            }
            shade *= 1.0f - 0.35f * std::abs(u) / 0.44f;  // darker toward the rim
            glm::vec3 c = glm::vec3(0.92f, 1.0f, 0.78f) * shade;
            c = glm::mix(c, glm::vec3(0.85f, 0.95f, 0.55f) * 0.75f, std::max(mid, 0.6f * side));  // pale veins
            if (stem) c = glm::vec3(0.55f, 0.5f, 0.3f) * 0.6f;
            const std::size_t i = 4 * (std::size_t(y) * kTexture + std::size_t(x));
            for (int k = 0; k < 3; ++k) px[i + std::size_t(k)] = sylva::texture::linear_to_srgb8(c[k]);
            px[i + 3] = static_cast<unsigned char>(std::lround(alpha * 255.0f));
        }
    auto out = OIIO::ImageOutput::create(file);
    if (!out) return false;
    OIIO::ImageSpec spec(kTexture, kTexture, 4, OIIO::TypeDesc::UINT8);
    return out->open(file, spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close();
}

// The cloud: leaves on a shell-heavy ellipsoid of radius 1 (0.85 high), each leaf facing
// mostly outward with a random twist, so the cluster reads as a crown part from any side.
bool write_cloud(const std::string& dir) {
    sylva::model::Pcg32 rng(11, 0x636c6f75);  // "clou"
    std::vector<glm::vec3> pos, nrm;
    std::vector<glm::vec2> uv;
    std::vector<std::uint16_t> idx;
    for (int l = 0; l < kLeaves; ++l) {
        glm::vec3 d;
        do {
            d = glm::vec3(rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f));
        } while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f);
        d = glm::normalize(d);
        const float r = 1.0f - kLeafLength * 0.6f - 0.55f * std::pow(rng.uniform01(), 2.0f);
        const glm::vec3 centre = d * r * glm::vec3(1.0f, 0.85f, 1.0f);
        // Leaf normal: outward, tilted up a little (leaves face the sky), plus noise.
        glm::vec3 n = glm::normalize(d + glm::vec3(0.0f, 0.5f, 0.0f) +
                                     0.5f * glm::vec3(rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f), rng.uniform(-1.0f, 1.0f)));
        glm::vec3 along = glm::cross(n, glm::vec3(rng.uniform(-1.0f, 1.0f), 1.0f, rng.uniform(-1.0f, 1.0f)));
        if (glm::length(along) < 1e-3f) along = glm::cross(n, glm::vec3(1, 0, 0));
        along = glm::normalize(along);
        const float twist = rng.uniform(-1.2f, 1.2f);
        along = glm::angleAxis(twist, n) * along;
        const glm::vec3 across = glm::normalize(glm::cross(along, n));
        const float len = kLeafLength * rng.uniform(0.8f, 1.2f), wid = len * 0.62f;
        const glm::vec3 base = centre - along * (len * 0.5f);
        const auto v0 = static_cast<std::uint16_t>(pos.size());
        const glm::vec3 corners[4] = {base - across * (wid * 0.5f), base + across * (wid * 0.5f),
                                      base + across * (wid * 0.5f) + along * len, base - across * (wid * 0.5f) + along * len};
        const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int c = 0; c < 4; ++c) {
            pos.push_back(corners[c]);
            nrm.push_back(n);
            uv.push_back(uvs[c]);
        }
        for (int k : {0, 1, 2, 0, 2, 3}) idx.push_back(static_cast<std::uint16_t>(v0 + k));
    }
    std::vector<char> bin;
    auto append = [&](const void* p, std::size_t n) {
        const std::size_t at = bin.size();
        bin.resize(at + n);
        std::memcpy(bin.data() + at, p, n);
        while (bin.size() % 4) bin.push_back(0);
        return at;
    };
    const std::size_t op = append(pos.data(), pos.size() * sizeof(glm::vec3));
    const std::size_t on = append(nrm.data(), nrm.size() * sizeof(glm::vec3));
    const std::size_t ou = append(uv.data(), uv.size() * sizeof(glm::vec2));
    const std::size_t oi = append(idx.data(), idx.size() * sizeof(std::uint16_t));
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (const auto& p : pos) lo = glm::min(lo, p), hi = glm::max(hi, p);
    using nlohmann::json;
    auto view = [](std::size_t off, std::size_t len, int target) {
        return json{{"buffer", 0}, {"byteOffset", off}, {"byteLength", len}, {"target", target}};
    };
    json g;
    g["asset"] = {{"version", "2.0"}, {"generator", "sylva-foliagegen"}};
    g["scene"] = 0;
    g["scenes"] = json::array({{{"nodes", json::array({0})}}});
    g["nodes"] = json::array({{{"name", "leafcloud"}, {"mesh", 0}}});
    g["meshes"] = json::array({{{"name", "leafcloud"},
                                {"primitives", json::array({{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
                                                             {"indices", 3},
                                                             {"material", 0}}})}}});
    g["materials"] = json::array({{{"name", "leaf"}, {"alphaMode", "MASK"}, {"alphaCutoff", 0.5}, {"doubleSided", true},
                                   {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}}}});
    g["textures"] = json::array({{{"source", 0}}});
    g["images"] = json::array({{{"uri", "leaf.png"}}});
    g["buffers"] = json::array({{{"uri", "leafcloud.bin"}, {"byteLength", bin.size()}}});
    g["bufferViews"] = json::array({view(op, pos.size() * 12, 34962), view(on, nrm.size() * 12, 34962),
                                    view(ou, uv.size() * 8, 34962), view(oi, idx.size() * 2, 34963)});
    g["accessors"] = json::array({{{"bufferView", 0}, {"componentType", 5126}, {"count", pos.size()}, {"type", "VEC3"},
                                   {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}},
                                  {{"bufferView", 1}, {"componentType", 5126}, {"count", nrm.size()}, {"type", "VEC3"}},
                                  {{"bufferView", 2}, {"componentType", 5126}, {"count", uv.size()}, {"type", "VEC2"}},
                                  {{"bufferView", 3}, {"componentType", 5123}, {"count", idx.size()}, {"type", "SCALAR"}}});
    std::ofstream(dir + "/leafcloud.gltf") << g.dump(1) << "\n";
    std::ofstream b(dir + "/leafcloud.bin", std::ios::binary);
    b.write(bin.data(), std::streamsize(bin.size()));
    return bool(b);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
        return 2;
    }
    const std::string dir = argv[1];
    return write_cloud(dir) && write_leaf(dir + "/leaf.png") ? 0 : 1;
}
