// The forest as glTF 2.0 binary through TinyGLTF (see forest_export.h).
#include "sylva/gltf/forest_export.h"

#include <stb_image_write.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "sylva/model/far_trees.h"
#include "sylva/model/frame_instances.h"
#include "sylva/texture/colour.h"
#include "sylva/texture/wang_tiles.h"

namespace sylva::gltf {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
constexpr int kU16 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kU32 = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kArray = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kElements = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;
// The bark texture: a torus of kPatch × kPatch Wang tiles whose edges match across its own
// borders, so it repeats seamlessly; an element ring has 6 quads, so the patch's width
// divides it and the ring's seam matches too.
constexpr int kPatch = 6;
// The file's JSON per animated joint (its node, two accessors, samplers and channels), and
// per node and accessor otherwise: what estimate_bytes adds to the binary data.
constexpr std::uint64_t kJsonPerJoint = 620, kJsonPerNode = 90, kJsonPerTree = 420;

// A stream that appends to a byte vector (the GLB is written once, without a string copy).
class VectorStream final : public std::streambuf {
public:
    VectorStream(std::vector<std::uint8_t>& out, std::size_t reserve) : out_(out) { out_.reserve(reserve); }

protected:
    int_type overflow(int_type c) override {
        if (c != traits_type::eof()) out_.push_back(static_cast<std::uint8_t>(c));
        return c;
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        out_.insert(out_.end(), reinterpret_cast<const std::uint8_t*>(s), reinterpret_cast<const std::uint8_t*>(s) + n);
        return n;
    }

private:
    std::vector<std::uint8_t>& out_;
};

// One mesh's vertex streams before they go into the buffer.
struct MeshData {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::u16vec4> joints;
    std::vector<glm::vec4> weights;
    std::vector<std::uint32_t> indices;
    bool empty() const { return indices.empty(); }
};

tinygltf::Value to_value(const nlohmann::json& j) {
    switch (j.type()) {
        case nlohmann::json::value_t::boolean: return tinygltf::Value(j.get<bool>());
        case nlohmann::json::value_t::number_integer:
        case nlohmann::json::value_t::number_unsigned: return tinygltf::Value(static_cast<int>(j.get<std::int64_t>()));
        case nlohmann::json::value_t::number_float: return tinygltf::Value(j.get<double>());
        case nlohmann::json::value_t::string: return tinygltf::Value(j.get<std::string>());
        case nlohmann::json::value_t::array: {
            tinygltf::Value::Array a;
            for (const auto& e : j) a.push_back(to_value(e));
            return tinygltf::Value(std::move(a));
        }
        case nlohmann::json::value_t::object: {
            tinygltf::Value::Object o;
            for (const auto& [k, v] : j.items()) o[k] = to_value(v);
            return tinygltf::Value(std::move(o));
        }
        default: return tinygltf::Value();
    }
}

// The rigid-with-scale transform of a record's world matrix composed with a joint pose.
struct Trs {
    glm::vec3 t{0.0f};
    glm::quat r{1.0f, 0.0f, 0.0f, 0.0f};
    float s = 1.0f;
};
Trs record_trs(const model::InstanceData& d, const model::JointPose& j) {
    const glm::mat3 m(glm::vec3(d.rows[0].x, d.rows[1].x, d.rows[2].x), glm::vec3(d.rows[0].y, d.rows[1].y, d.rows[2].y),
                      glm::vec3(d.rows[0].z, d.rows[1].z, d.rows[2].z));
    const float s = glm::length(m[0]);
    const glm::quat qr = glm::normalize(glm::quat_cast(m / s));
    const glm::quat qj(j.rotation.w, j.rotation.x, j.rotation.y, j.rotation.z);
    Trs out;
    out.s = s;
    out.r = glm::normalize(qr * qj);
    out.t = s * (qr * glm::vec3(j.translation)) + glm::vec3(d.rows[0].w, d.rows[1].w, d.rows[2].w);
    return out;
}
Trs cloud_trs(const model::FoliageData& c) {
    Trs out;
    out.t = glm::vec3(c.centre_radius);
    out.s = c.centre_radius.w;
    out.r = glm::angleAxis(float(c.variant % model::kFoliageYawVariants) * 1.5707963f, glm::vec3(0.0f, 1.0f, 0.0f));
    return out;
}

// Which trees the file animates and which static mesh each of the others wears.
struct Layout {
    bool shared = false;                    // trees share growth: a mesh a representative
    std::vector<std::uint32_t> animated;    // placements, ascending
    std::vector<std::uint8_t> is_animated;  // per placement
    std::uint32_t joints = 0;
    std::uint32_t frames = 1;
};

std::uint32_t tree_joints(const model::ElementSet& elements, const model::Tree& tree) {
    std::uint32_t n = static_cast<std::uint32_t>(tree.foliage.size());
    for (const auto& i : tree.instances) n += static_cast<std::uint32_t>(elements[i.element].joints.size());
    return n;
}

Layout layout(const model::ElementSet& elements, const scene::Forest& forest, const scene::SceneSpec& spec,
              const scene::CameraMatrices& camera) {
    Layout l;
    l.shared = !forest.prototype.empty();
    l.is_animated.assign(forest.placements.size(), 0);
    if (spec.frames < 2 || !spec.gltf.animation) return l;
    l.frames = spec.frames;
    std::vector<std::pair<float, std::uint32_t>> order;
    for (std::uint32_t t = 0; t < forest.placements.size(); ++t)
        order.push_back({glm::distance(forest.placements[t].position, camera.position), t});
    std::sort(order.begin(), order.end());
    for (const auto& [d, t] : order) {
        const std::uint32_t j = tree_joints(elements, forest.tree_at(t));
        if (j > 65535 || l.joints + j > kMaxAnimatedJoints) continue;  // JOINTS_0 is 16-bit
        l.joints += j;
        l.animated.push_back(t);
        l.is_animated[t] = 1;
    }
    std::sort(l.animated.begin(), l.animated.end());
    return l;
}

struct Writer {
    tinygltf::Model m;
    Writer() {
        m.asset.version = "2.0";
        m.asset.generator = std::string("Sylva ") + SYLVA_VERSION;
        m.buffers.emplace_back();
        m.scenes.emplace_back();
        m.defaultScene = 0;
    }
    std::vector<unsigned char>& data() { return m.buffers[0].data; }
    int view(const void* bytes, std::size_t n, int target, std::size_t stride = 0) {
        auto& d = data();
        while (d.size() % 4) d.push_back(0);
        tinygltf::BufferView v;
        v.buffer = 0;
        v.byteOffset = d.size();
        v.byteLength = n;
        v.target = target;
        v.byteStride = stride;
        const auto* b = static_cast<const unsigned char*>(bytes);
        d.insert(d.end(), b, b + n);
        m.bufferViews.push_back(v);
        return int(m.bufferViews.size()) - 1;
    }
    int accessor(int view, std::size_t offset, int component, int type, std::size_t count, bool normalized = false) {
        tinygltf::Accessor a;
        a.bufferView = view;
        a.byteOffset = offset;
        a.componentType = component;
        a.type = type;
        a.count = count;
        a.normalized = normalized;
        m.accessors.push_back(a);
        return int(m.accessors.size()) - 1;
    }
    template <class T>
    int array(const std::vector<T>& v, int component, int type, int target) {
        return accessor(view(v.data(), v.size() * sizeof(T), target), 0, component, type, v.size());
    }
    int positions(const std::vector<glm::vec3>& p, int target = kArray) {
        const int a = array(p, kFloat, TINYGLTF_TYPE_VEC3, target);
        glm::vec3 lo(0.0f), hi(0.0f);
        if (!p.empty()) lo = hi = p.front();
        for (const auto& x : p) {
            lo = glm::min(lo, x);
            hi = glm::max(hi, x);
        }
        m.accessors[std::size_t(a)].minValues = {lo.x, lo.y, lo.z};
        m.accessors[std::size_t(a)].maxValues = {hi.x, hi.y, hi.z};
        return a;
    }
    int primitive_mesh(const std::string& name, std::initializer_list<std::pair<const MeshData*, int>> parts) {
        tinygltf::Mesh mesh;
        mesh.name = name;
        for (const auto& [d, material] : parts) {
            if (!d || d->empty()) continue;
            tinygltf::Primitive p;
            p.mode = TINYGLTF_MODE_TRIANGLES;
            p.material = material;
            p.attributes["POSITION"] = positions(d->positions);
            p.attributes["NORMAL"] = array(d->normals, kFloat, TINYGLTF_TYPE_VEC3, kArray);
            if (!d->uvs.empty()) p.attributes["TEXCOORD_0"] = array(d->uvs, kFloat, TINYGLTF_TYPE_VEC2, kArray);
            if (!d->joints.empty()) {
                p.attributes["JOINTS_0"] = array(d->joints, kU16, TINYGLTF_TYPE_VEC4, kArray);
                p.attributes["WEIGHTS_0"] = array(d->weights, kFloat, TINYGLTF_TYPE_VEC4, kArray);
            }
            p.indices = array(d->indices, kU32, TINYGLTF_TYPE_SCALAR, kElements);
            mesh.primitives.push_back(std::move(p));
        }
        if (mesh.primitives.empty()) return -1;
        m.meshes.push_back(std::move(mesh));
        return int(m.meshes.size()) - 1;
    }
    int node(tinygltf::Node n, int parent = -1) {
        m.nodes.push_back(std::move(n));
        const int i = int(m.nodes.size()) - 1;
        if (parent < 0) m.scenes[0].nodes.push_back(i);
        else m.nodes[std::size_t(parent)].children.push_back(i);
        return i;
    }
    // `repeat`: the bark's patch (wrapped, mipmapped); otherwise a leaf texture, clamped and not
    // mipmapped: a box-filtered mip level averages thin leaves' alpha under the cut, and a
    // viewer's standard shader cannot raise it again as leaves.frag does.
    int png_texture(const std::string& name, const std::vector<std::uint8_t>& rgba, int w, int h, bool repeat) {
        std::vector<unsigned char> png;
        const auto sink = [](void* ctx, void* bytes, int n) {
            auto* out = static_cast<std::vector<unsigned char>*>(ctx);
            out->insert(out->end(), static_cast<unsigned char*>(bytes), static_cast<unsigned char*>(bytes) + n);
        };
        if (!stbi_write_png_to_func(sink, &png, w, h, 4, rgba.data(), w * 4))
            throw std::runtime_error("cannot encode the " + name + " texture");
        tinygltf::Image img;
        img.name = name;
        img.mimeType = "image/png";
        img.bufferView = view(png.data(), png.size(), 0);
        m.images.push_back(img);
        tinygltf::Sampler s;
        s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        s.minFilter = repeat ? TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR : TINYGLTF_TEXTURE_FILTER_LINEAR;
        s.wrapS = s.wrapT = repeat ? TINYGLTF_TEXTURE_WRAP_REPEAT : TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        m.samplers.push_back(s);
        tinygltf::Texture t;
        t.name = name;
        t.source = int(m.images.size()) - 1;
        t.sampler = int(m.samplers.size()) - 1;
        m.textures.push_back(t);
        return int(m.textures.size()) - 1;
    }
    int material(const std::string& name, glm::vec3 colour, int texture, bool leaf, float roughness) {
        tinygltf::Material mat;
        mat.name = name;
        mat.pbrMetallicRoughness.baseColorFactor = {texture >= 0 ? 1.0 : colour.x, texture >= 0 ? 1.0 : colour.y,
                                                    texture >= 0 ? 1.0 : colour.z, 1.0};
        mat.pbrMetallicRoughness.metallicFactor = 0.0;
        mat.pbrMetallicRoughness.roughnessFactor = roughness;
        if (texture >= 0) mat.pbrMetallicRoughness.baseColorTexture.index = texture;
        if (leaf) {
            mat.alphaMode = "MASK";
            mat.alphaCutoff = 0.5;
            mat.doubleSided = true;
        }
        m.materials.push_back(mat);
        return int(m.materials.size()) - 1;
    }
    // EXT_mesh_gpu_instancing's attributes on a node, from TRS per instance.
    void instances(tinygltf::Node& n, const std::vector<Trs>& trs) {
        std::vector<glm::vec3> t(trs.size()), s(trs.size());
        std::vector<glm::vec4> r(trs.size());
        for (std::size_t i = 0; i < trs.size(); ++i) {
            t[i] = trs[i].t;
            s[i] = glm::vec3(trs[i].s);
            r[i] = glm::vec4(trs[i].r.x, trs[i].r.y, trs[i].r.z, trs[i].r.w);
        }
        tinygltf::Value::Object attributes;
        attributes["TRANSLATION"] = tinygltf::Value(array(t, kFloat, TINYGLTF_TYPE_VEC3, 0));
        attributes["ROTATION"] = tinygltf::Value(array(r, kFloat, TINYGLTF_TYPE_VEC4, 0));
        attributes["SCALE"] = tinygltf::Value(array(s, kFloat, TINYGLTF_TYPE_VEC3, 0));
        tinygltf::Value::Object ext;
        ext["attributes"] = tinygltf::Value(std::move(attributes));
        n.extensions["EXT_mesh_gpu_instancing"] = tinygltf::Value(std::move(ext));
    }
};

void set_trs(tinygltf::Node& n, const Trs& x) {
    n.translation = {x.t.x, x.t.y, x.t.z};
    n.rotation = {x.r.x, x.r.y, x.r.z, x.r.w};
    if (x.s != 1.0f) n.scale = {x.s, x.s, x.s};
}

// A species' bark: a seamless torus of its exemplar's Wang tiles, tinted as branch.frag
// tints it (exemplar × species colour × 4, linear), 8-bit sRGB.
std::vector<std::uint8_t> bark_patch(const texture::BarkConfig& cfg, std::size_t exemplar, glm::vec3 tint, std::uint32_t seed, int& size) {
    texture::WangTileSet set;
    set.params = cfg.params;
    const int T = cfg.params.tile_size, C = cfg.params.colours, V = cfg.params.variants;
    size = T * kPatch;
    std::vector<std::uint8_t> out(std::size_t(size) * size * 4);
    const auto colour = [&](int kind, int x, int y) {
        return int(texture::bark_hash(seed ^ texture::bark_hash(std::uint32_t(kind * 7919 + y * kPatch + x + 1))) % std::uint32_t(C));
    };
    const texture::Srgb8Encoder encode;
    for (int y = 0; y < kPatch; ++y)
        for (int x = 0; x < kPatch; ++x) {
            const int n = colour(0, x, y), s = colour(0, x, (y + 1) % kPatch);
            const int w = colour(1, x, y), e = colour(1, (x + 1) % kPatch, y);
            const int variant = int(texture::bark_hash(seed + std::uint32_t(y * kPatch + x) * 0x85ebca6bu) % std::uint32_t(V));
            const std::uint8_t* tile = cfg.tile(exemplar, std::size_t(set.layer(model::PolygonType::Plain, n, e, s, w, variant)));
            for (int ty = 0; ty < T; ++ty)
                for (int tx = 0; tx < T; ++tx) {
                    const std::uint8_t* src = tile + 4 * (std::size_t(ty) * T + tx);
                    std::uint8_t* dst = out.data() + 4 * ((std::size_t(y) * T + ty) * std::size_t(size) + std::size_t(x) * T + tx);
                    for (int c = 0; c < 3; ++c) dst[c] = encode(encode.decode(src[c]) * tint[c] * 4.0f);
                    dst[3] = 255;
                }
        }
    return out;
}

// A species' leaves: its shoot texture as leaves.frag colours it (texture × 2 × the season's
// leaf colour, linear), straight alpha.
std::vector<std::uint8_t> leaf_texture(const model::Foliage& f, int layer, glm::vec3 colour) {
    const std::size_t n = std::size_t(f.texture_size) * f.texture_size;
    std::vector<std::uint8_t> out(4 * n);
    const std::uint8_t* src = f.texture_rgba8.data() + 4 * n * std::size_t(layer);
    const texture::Srgb8Encoder encode;
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) out[4 * i + c] = encode(encode.decode(src[4 * i + c]) * 2.0f * colour[c]);
        out[4 * i + 3] = src[4 * i + 3];
    }
    return out;
}

// The bark of a record, skinned into `out` (positions relative to `origin`), with its
// element's UVs in quad units over the patch. `palette`: the pose's whole palette.
void append_wood(MeshData& out, const model::Element& e, const model::InstanceData& d, const model::JointPose* palette, glm::vec3 origin) {
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    for (std::uint32_t v = 0; v < e.mesh.positions.size(); ++v) {
        out.positions.push_back(model::skinned_position(e, d, palette, v) - origin);
        out.normals.push_back(model::skinned_normal(e, d, palette, v));
        out.uvs.push_back({e.mesh.uvs[v].x / float(kPatch), -e.mesh.uvs[v].y / float(kPatch)});
    }
    for (const auto& q : e.mesh.quads)
        for (const std::uint32_t i : {q[0], q[1], q[2], q[0], q[2], q[3]}) out.indices.push_back(base + i);
}
// The same in bind space for a skinned tree: element positions, joints from `first_joint`,
// the element's weights.
void append_wood_bind(MeshData& out, const model::Element& e, std::uint32_t first_joint) {
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    for (std::uint32_t v = 0; v < e.mesh.positions.size(); ++v) {
        out.positions.push_back(e.mesh.positions[v]);
        out.normals.push_back(e.mesh.normals[v]);
        out.uvs.push_back({e.mesh.uvs[v].x / float(kPatch), -e.mesh.uvs[v].y / float(kPatch)});
        glm::u16vec4 j;
        glm::vec4 w = e.mesh.weights[v];
        for (int k = 0; k < 4; ++k) j[k] = static_cast<std::uint16_t>(w[k] > 0.0f ? first_joint + e.mesh.joints[v][k] : 0u);
        out.joints.push_back(j);
        out.weights.push_back(w);
    }
    for (const auto& q : e.mesh.quads)
        for (const std::uint32_t i : {q[0], q[1], q[2], q[0], q[2], q[3]}) out.indices.push_back(base + i);
}
void append_cloud(MeshData& out, const model::LeafCloud& c, const Trs& x, glm::vec3 origin, int joint) {
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    for (std::size_t v = 0; v < c.positions.size(); ++v) {
        if (joint >= 0) {
            out.positions.push_back(c.positions[v]);
            out.normals.push_back(c.normals[v]);
            out.joints.push_back(glm::u16vec4(std::uint16_t(joint), 0, 0, 0));
            out.weights.push_back(glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
        } else {
            out.positions.push_back(x.t + x.s * (x.r * c.positions[v]) - origin);
            out.normals.push_back(x.r * c.normals[v]);
        }
        out.uvs.push_back(c.uvs[v]);
    }
    for (const std::uint32_t i : c.indices) out.indices.push_back(base + i);
}

std::uint64_t mesh_bytes(std::uint64_t vertices, std::uint64_t triangles, bool skinned) {
    return vertices * (32 + (skinned ? 24 : 0)) + triangles * 12;
}

}  // namespace

std::uint64_t estimate_bytes(const model::ElementSet& elements, const scene::Forest& forest, const scene::SceneSpec& spec,
                             const scene::CameraMatrices& camera, std::uint32_t cloud_vertices, std::uint32_t cloud_triangles) {
    const Layout l = layout(elements, forest, spec, camera);
    const bool flat = spec.gltf.flat;
    const auto tree_bytes = [&](const model::Tree& t, bool with_clouds, bool skinned) {
        std::uint64_t v = 0, tri = 0;
        for (const auto& i : t.instances) {
            v += elements[i.element].mesh.positions.size();
            tri += 2 * elements[i.element].mesh.quads.size();
        }
        if (with_clouds) {
            v += std::uint64_t(t.foliage.size()) * cloud_vertices;
            tri += std::uint64_t(t.foliage.size()) * cloud_triangles;
        }
        return mesh_bytes(v, tri, skinned);
    };
    std::uint64_t bytes = 400'000;  // textures of a species or two, the terrain's share below
    const std::uint64_t n = forest.placements.size();
    if (l.shared) {
        for (const auto& t : forest.trees) bytes += tree_bytes(t, true, false);
        bytes += n * (40 + (flat ? kJsonPerNode : 0) + kJsonPerTree);
    } else {
        for (std::uint32_t t = 0; t < n; ++t) {
            if (l.is_animated[t]) continue;
            const model::Tree& tree = forest.tree_at(t);
            bytes += tree_bytes(tree, false, false) + kJsonPerTree + kJsonPerNode;
            bytes += std::uint64_t(tree.foliage.size()) * (flat ? kJsonPerNode : 40);  // a node or an instance a cloud
        }
        bytes += mesh_bytes(cloud_vertices, cloud_triangles, false);
    }
    for (const std::uint32_t t : l.animated) bytes += tree_bytes(forest.tree_at(t), false, true) + kJsonPerTree;
    bytes += std::uint64_t(l.joints) * (kJsonPerJoint + 64 + std::uint64_t(l.frames) * 28);
    if (!forest.terrain->flat()) {
        const std::uint64_t sx = std::min<std::uint64_t>(forest.terrain->nx(), kMaxTerrainSide);
        const std::uint64_t sz = std::min<std::uint64_t>(forest.terrain->nz(), kMaxTerrainSide);
        bytes += mesh_bytes(sx * sz, 2 * sx * sz, false);
    }
    return bytes;
}

ExportedForest export_forest(const ForestSource& src) {
    if (src.cameras.empty()) throw std::invalid_argument("a forest's export needs its camera");
    const auto t_start = Clock::now();
    ExportedForest result;
    ExportStats& st = result.stats;
    const scene::Forest& forest = src.forest;
    const scene::SceneSpec& spec = src.spec;
    const model::ElementSet& elements = src.elements;
    const Layout l = layout(elements, forest, spec, src.cameras.front());
    const bool flat = spec.gltf.flat;
    st.instanced = !flat;
    st.trees = static_cast<std::uint32_t>(forest.placements.size());
    st.frames = l.frames;
    Writer w;
    const auto& species = src.species.species();

    // Materials a species: bark (the Wang-tile patch, or its colour) and leaves.
    const bool bark_tex = src.bark && !src.bark->empty() && src.bark_config >= 0 && std::size_t(src.bark_config) < src.bark->configs.size();
    std::vector<int> bark_mat(species.size(), -1), leaf_mat(species.size(), -1);
    const auto bark_material = [&](std::size_t s) {
        if (bark_mat[s] >= 0) return bark_mat[s];
        int tex = -1;
        if (bark_tex) {
            const int ex = src.bark_exemplar >= 0 ? src.bark_exemplar : src.bark->find(species[s].bark_exemplar);
            if (ex >= 0) {
                int size = 0;
                const auto rgba = bark_patch(src.bark->configs[std::size_t(src.bark_config)], std::size_t(ex), species[s].bark_colour,
                                             static_cast<std::uint32_t>(spec.seed * 2654435761u + s), size);
                tex = w.png_texture(species[s].name + " bark", rgba, size, size, true);
            }
        }
        return bark_mat[s] = w.material(species[s].name + " bark", species[s].bark_colour, tex, false, 0.9f);
    };
    const bool leaves = src.foliage && !src.foliage->cloud.positions.empty();
    const auto leaf_material = [&](std::size_t s) {
        if (leaf_mat[s] >= 0) return leaf_mat[s];
        const glm::vec3 colour = species[s].leaf_colour_in(spec.forest.season);
        int tex = -1;
        const int layer = src.foliage->find(species[s].leaf);
        if (layer >= 0 && src.foliage->texture_size > 0) {
            const auto rgba = leaf_texture(*src.foliage, layer, colour);
            tex = w.png_texture(species[s].name + " leaves", rgba, int(src.foliage->texture_size), int(src.foliage->texture_size), false);
        }
        return leaf_mat[s] = w.material(species[s].name + " leaves", colour, tex, true, 0.7f);
    };
    const auto truth = [&](std::uint32_t t) {
        nlohmann::json j = t < src.truth.size() ? src.truth[t] : nlohmann::json{{"id", t + 1}};
        j["sylva_class"] = "tree";
        return j;
    };
    const model::LeafCloud* cloud = leaves ? &src.foliage->cloud : nullptr;
    // The one leaf-cloud mesh, a copy a species' leaf material (instanced, or a node a cloud).
    std::vector<int> cloud_mesh(species.size(), -1);
    const auto cloud_mesh_of = [&](std::size_t s) {
        if (cloud_mesh[s] >= 0) return cloud_mesh[s];
        MeshData unit;
        append_cloud(unit, *cloud, Trs{}, glm::vec3(0.0f), -1);
        st.triangles += unit.indices.size() / 3;
        return cloud_mesh[s] = w.primitive_mesh(species[s].name + " leaf cloud", {{&unit, leaf_material(s)}});
    };
    const auto cloud_node = [&](std::size_t s, const Trs& x, int parent, std::uint32_t tree) {
        tinygltf::Node n;
        n.mesh = cloud_mesh_of(s);
        set_trs(n, x);
        n.extras = to_value(nlohmann::json{{"sylva_class", "tree"}, {"id", tree + 1}});
        ++st.cloud_nodes;
        return w.node(std::move(n), parent);
    };

    // The static trees.
    auto t0 = Clock::now();
    model::FrameInstances pose;
    std::vector<model::TreePlacement> local;
    if (l.shared) {
        // Each representative posed alone at the origin with placement scale 1 (the far trees'
        // bakes do the same); an instance is its placement's translation, yaw and scale.
        local.resize(forest.trees.size());
        for (std::uint32_t t = 0; t < forest.placements.size(); ++t) local[forest.prototype[t]].species = forest.placements[t].species;
        model::PoseInput in = scene::pose_input(forest, spec);
        in.placements = local;
        in.prototype = {};
        in.rest_trees = {};
        in.representative = {};
        pose.pose(elements, in);
    } else if (l.animated.size() < forest.placements.size()) {
        pose.pose(elements, scene::pose_input(forest, spec));
    }
    st.pose_ms += ms_since(t0);
    t0 = Clock::now();
    // Per posed tree, its clouds (trees are numbered + 1 in the records).
    std::vector<std::vector<std::uint32_t>> clouds_of(std::max(forest.trees.size(), forest.placements.size()));
    for (std::uint32_t c = 0; c < pose.foliage().size(); ++c) {
        const std::uint32_t t = (pose.foliage()[c].tree_species & model::kTreeIndexMask) - 1;
        if (t < clouds_of.size()) clouds_of[t].push_back(c);
    }
    const auto static_tree_mesh = [&](std::uint32_t posed_index, glm::vec3 origin, bool with_clouds, const std::string& name) {
        const model::Tree& tree = l.shared ? forest.trees[posed_index] : forest.tree_at(posed_index);
        const auto sp = std::size_t(l.shared ? local[posed_index].species : forest.placements[posed_index].species);
        MeshData wood, leaf;
        for (std::size_t i = 0; i < tree.instances.size(); ++i) {
            const model::InstanceData& d = pose.instances()[pose.record_of(posed_index, i)];
            append_wood(wood, elements[tree.instances[i].element], d, pose.palette().data(), origin);
        }
        if (with_clouds && cloud)
            for (const std::uint32_t c : clouds_of[posed_index]) append_cloud(leaf, *cloud, cloud_trs(pose.foliage()[c]), origin, -1);
        st.triangles += (wood.indices.size() + leaf.indices.size()) / 3;
        ++st.tree_meshes;
        return w.primitive_mesh(name, {{&wood, bark_material(sp)}, {&leaf, leaf.empty() ? -1 : leaf_material(sp)}});
    };
    std::vector<std::vector<Trs>> cloud_instances(species.size());
    std::vector<tinygltf::Value::Array> cloud_trees(species.size());
    if (l.shared) {
        std::vector<int> mesh(forest.trees.size(), -1);
        std::vector<std::vector<std::uint32_t>> members(forest.trees.size());
        for (std::uint32_t t = 0; t < forest.placements.size(); ++t)
            if (!l.is_animated[t]) members[forest.prototype[t]].push_back(t);
        for (std::uint32_t k = 0; k < forest.trees.size(); ++k) {
            if (members[k].empty()) continue;
            mesh[k] = static_tree_mesh(k, glm::vec3(0.0f), true,
                                       species[std::size_t(local[k].species)].name + " representative " + std::to_string(k));
            const auto trs_of = [&](std::uint32_t t) {
                const model::TreePlacement& p = forest.placements[t];
                return Trs{p.position, glm::angleAxis(p.yaw, glm::vec3(0.0f, 1.0f, 0.0f)), p.scale};
            };
            if (flat) {
                for (const std::uint32_t t : members[k]) {
                    tinygltf::Node n;
                    n.name = "tree " + std::to_string(t + 1);
                    n.mesh = mesh[k];
                    set_trs(n, trs_of(t));
                    n.extras = to_value(truth(t));
                    w.node(std::move(n));
                }
            } else {
                tinygltf::Node n;
                n.name = species[std::size_t(local[k].species)].name + " representative " + std::to_string(k) + " × " +
                         std::to_string(members[k].size());
                n.mesh = mesh[k];
                std::vector<Trs> trs;
                nlohmann::json trees = nlohmann::json::array();
                for (const std::uint32_t t : members[k]) {
                    trs.push_back(trs_of(t));
                    trees.push_back(truth(t));
                }
                w.instances(n, trs);
                n.extras = to_value(nlohmann::json{{"sylva_class", "tree"}, {"trees", trees}});
                st.tree_instances += static_cast<std::uint32_t>(trs.size());
                w.node(std::move(n));
            }
        }
    } else {
        for (std::uint32_t t = 0; t < forest.placements.size(); ++t) {
            if (l.is_animated[t]) continue;
            const glm::vec3 base = forest.placements[t].position;
            tinygltf::Node n;
            n.name = "tree " + std::to_string(t + 1);
            n.mesh = static_tree_mesh(t, base, false, n.name);
            n.translation = {base.x, base.y, base.z};
            n.extras = to_value(truth(t));
            const int node = w.node(std::move(n));
            if (!cloud) continue;
            const auto sp = std::size_t(forest.placements[t].species);
            for (const std::uint32_t c : clouds_of[t]) {
                Trs x = cloud_trs(pose.foliage()[c]);
                if (flat) {  // a node a cloud under its tree, the cloud mesh shared
                    x.t -= base;
                    cloud_node(sp, x, node, t);
                    continue;
                }
                cloud_instances[sp].push_back(x);
                cloud_trees[sp].push_back(tinygltf::Value(int(t + 1)));
            }
        }
        // The leaf clouds of the static trees: one mesh, a node of instances a species.
        if (!flat && cloud) {
            for (std::size_t s = 0; s < species.size(); ++s) {
                if (cloud_instances[s].empty()) continue;
                tinygltf::Node n;
                n.name = species[s].name + " leaf clouds × " + std::to_string(cloud_instances[s].size());
                n.mesh = cloud_mesh_of(s);
                w.instances(n, cloud_instances[s]);
                tinygltf::Value::Object extras;
                extras["sylva_class"] = tinygltf::Value(std::string("tree"));
                extras["tree_ids"] = tinygltf::Value(std::move(cloud_trees[s]));
                n.extras = tinygltf::Value(std::move(extras));
                st.cloud_instances += cloud_instances[s].size();
                w.node(std::move(n));
            }
        }
    }
    st.build_ms += ms_since(t0);

    // The animated trees: skinned meshes, a joint a record's joint and a joint a cloud.
    if (!l.animated.empty()) {
        t0 = Clock::now();
        std::vector<model::FrameInstances> frames(l.frames);
        model::PoseInput in = scene::pose_input(forest, spec);
        in.partial = l.animated.size() != forest.placements.size();
        in.posed = l.animated;
        for (std::uint32_t f = 0; f < l.frames; ++f) {
            in.time = spec.time + float(f) / spec.fps;
            frames[f].pose(elements, in);
        }
        st.pose_ms += ms_since(t0);
        t0 = Clock::now();
        std::vector<std::vector<std::uint32_t>> clouds_f0(forest.placements.size());
        for (std::uint32_t c = 0; c < frames[0].foliage().size(); ++c) {
            const std::uint32_t t = (frames[0].foliage()[c].tree_species & model::kTreeIndexMask) - 1;
            if (t < clouds_f0.size()) clouds_f0[t].push_back(c);
        }
        std::vector<float> times(l.frames);
        for (std::uint32_t f = 0; f < l.frames; ++f) times[f] = float(f) / spec.fps;
        const int time_acc = w.array(times, kFloat, TINYGLTF_TYPE_SCALAR, 0);
        w.m.accessors[std::size_t(time_acc)].minValues = {0.0};
        w.m.accessors[std::size_t(time_acc)].maxValues = {double(times.back())};
        tinygltf::Animation anim;
        anim.name = "wind";
        std::vector<glm::vec3> all_t;
        std::vector<glm::vec4> all_r;
        struct Channel {
            int node;
            std::size_t first;  // into all_t / all_r, frames entries
        };
        std::vector<Channel> channels;
        for (const std::uint32_t t : l.animated) {
            const model::Tree& tree = forest.tree_at(t);
            const auto sp = std::size_t(forest.placements[t].species);
            const glm::vec3 base = forest.placements[t].position;
            tinygltf::Node root;
            root.name = "tree " + std::to_string(t + 1);
            root.translation = {base.x, base.y, base.z};
            root.extras = to_value(truth(t));
            const int root_node = w.node(std::move(root));
            MeshData wood;
            std::vector<glm::mat4> ibm;
            std::vector<int> joint_nodes;
            const auto add_joint = [&](const std::string& name, const std::vector<Trs>& per_frame) {
                tinygltf::Node jn;
                jn.name = name;
                Trs x = per_frame[0];
                x.t -= base;
                set_trs(jn, x);
                const int id = w.node(std::move(jn), root_node);
                joint_nodes.push_back(id);
                channels.push_back({id, all_t.size()});
                for (const Trs& p : per_frame) {
                    all_t.push_back(p.t - base);
                    all_r.push_back(glm::vec4(p.r.x, p.r.y, p.r.z, p.r.w));
                }
            };
            std::vector<Trs> per_frame(l.frames);
            for (std::size_t i = 0; i < tree.instances.size(); ++i) {
                const model::Element& e = elements[tree.instances[i].element];
                const auto first = static_cast<std::uint32_t>(joint_nodes.size());
                const model::InstanceData& d0 = frames[0].instances()[frames[0].record_of(t, i)];
                for (std::uint32_t j = 0; j < e.joints.size(); ++j) {
                    for (std::uint32_t f = 0; f < l.frames; ++f) {
                        const model::InstanceData& d = frames[f].instances()[frames[f].record_of(t, i)];
                        per_frame[f] = record_trs(d, frames[f].palette()[d.palette + j]);
                    }
                    add_joint("e" + std::to_string(i) + "." + std::to_string(j), per_frame);
                    glm::mat4 b(1.0f);
                    b[1][1] = d0.stretch;  // bind space is the element's, stretched before the joints
                    ibm.push_back(b);
                }
                append_wood_bind(wood, e, first);
            }
            if (cloud)  // a node a cloud, the cloud mesh shared, moved by its own channels
                for (std::size_t c = 0; c < clouds_f0[t].size(); ++c) {
                    for (std::uint32_t f = 0; f < l.frames; ++f) {
                        // Clouds come in the same order every frame (the tree's anchors).
                        const std::size_t idx = clouds_f0[t][c];
                        per_frame[f] = cloud_trs(frames[f].foliage()[std::min(idx, frames[f].foliage().size() - 1)]);
                    }
                    Trs x = per_frame[0];
                    x.t -= base;
                    const int id = cloud_node(sp, x, root_node, t);
                    channels.push_back({id, all_t.size()});
                    for (const Trs& p : per_frame) {
                        all_t.push_back(p.t - base);
                        all_r.push_back(glm::vec4(p.r.x, p.r.y, p.r.z, p.r.w));
                    }
                }
            tinygltf::Skin skin;
            skin.name = "tree " + std::to_string(t + 1);
            skin.skeleton = root_node;
            skin.joints = joint_nodes;
            skin.inverseBindMatrices = w.array(ibm, kFloat, TINYGLTF_TYPE_MAT4, 0);
            w.m.skins.push_back(skin);
            tinygltf::Node mesh_node;
            mesh_node.name = "tree " + std::to_string(t + 1) + " skinned";
            mesh_node.mesh = w.primitive_mesh(mesh_node.name, {{&wood, bark_material(sp)}});
            mesh_node.skin = int(w.m.skins.size()) - 1;
            mesh_node.extras = to_value(nlohmann::json{{"sylva_class", "tree"}, {"id", t + 1}});
            w.node(std::move(mesh_node));
            st.triangles += wood.indices.size() / 3;
            st.joints += static_cast<std::uint32_t>(joint_nodes.size());
            ++st.animated_trees;
        }
        const int tv = w.view(all_t.data(), all_t.size() * sizeof(glm::vec3), 0);
        const int rv = w.view(all_r.data(), all_r.size() * sizeof(glm::vec4), 0);
        for (const Channel& c : channels) {
            const int ta = w.accessor(tv, c.first * sizeof(glm::vec3), kFloat, TINYGLTF_TYPE_VEC3, l.frames);
            const int ra = w.accessor(rv, c.first * sizeof(glm::vec4), kFloat, TINYGLTF_TYPE_VEC4, l.frames);
            for (const auto& [acc, path] : {std::pair{ta, "translation"}, std::pair{ra, "rotation"}}) {
                tinygltf::AnimationSampler s;
                s.input = time_acc;
                s.output = acc;
                s.interpolation = "LINEAR";
                anim.samplers.push_back(s);
                tinygltf::AnimationChannel ch;
                ch.sampler = int(anim.samplers.size()) - 1;
                ch.target_node = c.node;
                ch.target_path = path;
                anim.channels.push_back(ch);
            }
        }
        w.m.animations.push_back(std::move(anim));
        st.build_ms += ms_since(t0);
    }

    // The ground: the terrain's grid (every k-th sample), or a plain under the forest.
    {
        MeshData g;
        const model::Terrain& terrain = *forest.terrain;
        if (terrain.flat()) {
            // Out to the camera's far plane, as the renderer's ground runs to the horizon.
            float r = std::max(10.0f, src.cameras.front().lens.far_m);
            for (const auto& p : forest.placements) r = std::max(r, std::max(std::abs(p.position.x), std::abs(p.position.z)) + 15.0f);
            for (const glm::vec2 c : {glm::vec2(-r, -r), glm::vec2(r, -r), glm::vec2(r, r), glm::vec2(-r, r)}) {
                g.positions.push_back({c.x, 0.0f, c.y});
                g.normals.push_back({0.0f, 1.0f, 0.0f});
            }
            g.indices = {0, 2, 1, 0, 3, 2};
        } else {
            const std::uint32_t nx = terrain.nx(), nz = terrain.nz();
            const std::uint32_t k = std::max<std::uint32_t>(1, (std::max(nx, nz) + kMaxTerrainSide - 2) / (kMaxTerrainSide - 1));
            const std::uint32_t sx = (nx - 1) / k + 1, sz = (nz - 1) / k + 1;
            for (std::uint32_t j = 0; j < sz; ++j)
                for (std::uint32_t i = 0; i < sx; ++i) {
                    const glm::vec2 o = terrain.origin() + terrain.cell() * glm::vec2(float(i * k), float(j * k));
                    const float h = terrain.heights()[std::size_t(j * k) * nx + i * k];
                    g.positions.push_back({o.x, h, o.y});
                    g.normals.push_back(terrain.normal(o.x, o.y));
                }
            for (std::uint32_t j = 0; j + 1 < sz; ++j)
                for (std::uint32_t i = 0; i + 1 < sx; ++i) {
                    const std::uint32_t a = j * sx + i, b = a + 1, c = a + sx + 1, d = a + sx;
                    for (const std::uint32_t v : {a, c, b, a, d, c}) g.indices.push_back(v);
                }
        }
        const int mat = w.material("ground", spec.light.ground_colour, -1, false, 1.0f);
        tinygltf::Node n;
        n.name = "terrain";
        n.mesh = w.primitive_mesh("terrain", {{&g, mat}});
        n.extras = to_value(nlohmann::json{{"sylva_class", "ground"}});
        st.triangles += g.indices.size() / 3;
        w.node(std::move(n));
    }

    // The cameras (every view, the first the scene's default) and the sun.
    {
        for (std::size_t c = 0; c < src.cameras.size(); ++c) {
            const scene::CameraMatrices& view = src.cameras[c];
            const scene::Lens& lens = view.lens;
            const std::string name = c == 0 ? "camera" : "camera " + std::to_string(c + 1);
            tinygltf::Camera cam;
            cam.name = name;
            if (lens.projection == scene::Projection::Orthographic) {
                cam.type = "orthographic";
                cam.orthographic.ymag = 0.5 * lens.ortho_height_m;
                cam.orthographic.xmag = 0.5 * lens.ortho_height_m * lens.aspect();
                cam.orthographic.znear = lens.near_m;
                cam.orthographic.zfar = lens.far_m;
            } else {
                // A fisheye is written as the perspective camera of its field, capped below 180°.
                cam.type = "perspective";
                cam.perspective.yfov = std::min(lens.fov_rad, 2.9f);
                cam.perspective.aspectRatio = lens.aspect();
                cam.perspective.znear = lens.near_m;
                cam.perspective.zfar = lens.far_m;
            }
            w.m.cameras.push_back(cam);
            const glm::mat4 inv = glm::inverse(view.view);
            tinygltf::Node n;
            n.name = name;
            n.camera = int(w.m.cameras.size()) - 1;
            const glm::quat q = glm::normalize(glm::quat_cast(glm::mat3(inv)));
            n.translation = {inv[3].x, inv[3].y, inv[3].z};
            n.rotation = {q.x, q.y, q.z, q.w};
            n.extras = to_value(nlohmann::json{{"projection", lens.projection == scene::Projection::Fisheye ? "fisheye" : cam.type},
                                               {"fov_rad", lens.fov_rad},
                                               {"width", lens.width},
                                               {"height", lens.height}});
            w.node(std::move(n));
        }

        tinygltf::Light sun;
        sun.name = "sun";
        sun.type = "directional";
        sun.color = {spec.light.sun_colour.x, spec.light.sun_colour.y, spec.light.sun_colour.z};
        sun.intensity = spec.light.sun_intensity;
        w.m.lights.push_back(sun);
        tinygltf::Node s;
        s.name = "sun";
        // A directional light shines along its node's −z: turn −z onto −sun_direction.
        const glm::quat r = glm::quat(glm::vec3(0.0f, 0.0f, -1.0f), -glm::normalize(spec.light.sun_direction));
        s.rotation = {r.x, r.y, r.z, r.w};
        tinygltf::Value::Object light;
        light["light"] = tinygltf::Value(0);
        s.extensions["KHR_lights_punctual"] = tinygltf::Value(std::move(light));
        w.node(std::move(s));
    }

    w.m.extensionsUsed.push_back("KHR_lights_punctual");
    if (st.tree_instances > 0 || st.cloud_instances > 0) {
        w.m.extensionsUsed.push_back("EXT_mesh_gpu_instancing");
        w.m.extensionsRequired.push_back("EXT_mesh_gpu_instancing");
    }
    tinygltf::Value::Object extras;
    extras["generator"] = tinygltf::Value(std::string("Sylva ") + SYLVA_VERSION);
    extras["seed"] = tinygltf::Value(int(spec.seed & 0x7fffffff));
    extras["trees"] = tinygltf::Value(int(st.trees));
    extras["animated_trees"] = tinygltf::Value(int(l.animated.size()));
    extras["axes"] = tinygltf::Value(std::string("x east, y up, z south (the scene's axes), metres"));
    w.m.scenes[0].name = "forest";
    w.m.scenes[0].extras = tinygltf::Value(std::move(extras));
    st.nodes = static_cast<std::uint32_t>(w.m.nodes.size());

    t0 = Clock::now();
    VectorStream sink(result.glb, w.data().size() + (8u << 20));
    std::ostream out(&sink);
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&w.m, out, false, true) || !out)
        throw std::runtime_error("glTF: the container could not be written");
    st.write_ms = ms_since(t0);
    st.bytes = result.glb.size();
    (void)t_start;
    return result;
}

}  // namespace sylva::gltf
