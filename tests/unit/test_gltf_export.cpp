// The forest as glTF (gltf::export_forest): read back with TinyGLTF's loader, the file must
// place what the renderer draws — the wood skinned exactly, the clouds where leaves.vert puts
// them, the instances at their placements, the animation's joints at every frame's pose —
// and carry the trees' truth, the camera, the sun and the materials.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "cpu_profile.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/frame/scene_plan.h"
#include "sylva/gltf/forest_export.h"
#include "sylva/image/assets.h"
#include "sylva/scene/scene.h"
#include "sylva/texture/wang_tiles.h"
#include "test_support.h"

using namespace sylva;

namespace {

const model::Foliage& foliage() {
    static const model::Foliage f = image::load_foliage(test::assets_dir() / "foliage");
    return f;
}

// One exemplar's 32-px, 2-colour tiles: every species wears it (bark_exemplar 0).
const texture::BarkLibrary& bark() {
    static const texture::BarkLibrary lib = [] {
        texture::BarkLibrary b;
        b.names = {"furrowed"};
        texture::BarkConfig c;
        c.params = texture::WangParams{32, 2, 2, 1};
        c.append(texture::synthesize_wang_tiles(texture::make_bark_exemplar("furrowed", 128, 1), c.params));
        b.configs.push_back(std::move(c));
        return b;
    }();
    return lib;
}

struct Exported {
    frame::ScenePlan plan;
    gltf::ExportedForest file;
    tinygltf::Model model;
};

Exported export_scene(const std::string& json) {
    Exported e;
    const scene::SceneSpec spec = scene::parse_scene(json);
    frame::PlanOptions po;
    frame::Readback rb;
    rb.model = true;
    po.readback = rb;
    po.pose_threads = 1;
    e.plan = frame::plan_scene(test::cpu_profile(), test::default_elements(), test::default_species(), spec, po);
    const auto dims = frame::measure_forest(*e.plan.forest, test::default_elements(), test::default_species(), 1.0f);
    std::vector<nlohmann::json> truth;
    for (std::size_t t = 0; t < dims.size(); ++t)
        truth.push_back(frame::tree_truth(*e.plan.forest, t, test::default_species(), &dims[t], e.plan.forest->placements[t].position));
    gltf::ForestSource src{test::default_elements(), test::default_species(), *e.plan.forest, e.plan.spec, e.plan.cameras};
    src.foliage = &foliage();
    src.bark = &bark();
    src.bark_config = 0;
    src.bark_exemplar = 0;
    src.truth = truth;
    e.file = gltf::export_forest(src);
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    const bool ok = loader.LoadBinaryFromMemory(&e.model, &err, &warn, e.file.glb.data(), static_cast<unsigned>(e.file.glb.size()));
    EXPECT_TRUE(ok) << err;
    return e;
}

template <class T>
const T* data_of(const tinygltf::Model& m, int accessor) {
    const auto& a = m.accessors[std::size_t(accessor)];
    const auto& v = m.bufferViews[std::size_t(a.bufferView)];
    return reinterpret_cast<const T*>(m.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset);
}

const tinygltf::Node* node_named(const tinygltf::Model& m, const std::string& name) {
    for (const auto& n : m.nodes)
        if (n.name == name) return &n;
    return nullptr;
}

glm::mat4 trs_matrix(const tinygltf::Node& n) {
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3) m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4)
        m *= glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3) m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
    return m;
}

}  // namespace

TEST(GltfExport, OneTreeIsItsSkinnedBarkItsCloudsTheCameraAndTheSun) {
    const auto e =
        export_scene(R"({"seed": 5, "forest": {"trees": 1, "species": [{"name": "oak"}]}, "image": {"width": 320, "height": 180}})");
    const tinygltf::Model& m = e.model;
    const auto& forest = *e.plan.forest;
    const auto& st = e.file.stats;
    EXPECT_EQ(st.trees, 1u);
    EXPECT_EQ(st.tree_meshes, 1u);
    EXPECT_EQ(st.bytes, e.file.glb.size());
    ASSERT_EQ(m.extensionsRequired, std::vector<std::string>{"EXT_mesh_gpu_instancing"});

    // The tree's node stands at its trunk base; its bark is the first frame's skinned wood.
    const tinygltf::Node* tree = node_named(m, "tree 1");
    ASSERT_NE(tree, nullptr);
    const glm::vec3 base = forest.placements[0].position;
    EXPECT_NEAR(tree->translation[0], base.x, 1e-5);
    EXPECT_NEAR(tree->translation[2], base.z, 1e-5);
    const auto& wood = m.meshes[std::size_t(tree->mesh)].primitives.at(0);
    const glm::vec3* p = data_of<glm::vec3>(m, wood.attributes.at("POSITION"));
    model::FrameInstances pose;
    pose.pose(test::default_elements(), scene::pose_input(forest, e.plan.spec));
    const model::Tree& grown = forest.tree_at(0);
    std::size_t v = 0;
    float worst = 0.0f;
    for (std::size_t i = 0; i < grown.instances.size(); ++i) {
        const model::Element& el = test::default_elements()[grown.instances[i].element];
        const auto& d = pose.instances()[pose.record_of(0, i)];
        for (std::uint32_t k = 0; k < el.mesh.positions.size(); ++k, ++v)
            worst = std::max(worst, glm::distance(p[v] + base, model::skinned_position(el, d, pose.palette().data(), k)));
    }
    EXPECT_EQ(v, m.accessors[std::size_t(wood.attributes.at("POSITION"))].count);
    EXPECT_LT(worst, 1e-4f) << "the bark is skinned as the renderer skins it";

    // The truth in its extras: what measure_forest gives.
    const auto dims = frame::measure_forest(forest, test::default_elements(), test::default_species(), 1.0f);
    ASSERT_TRUE(tree->extras.Has("height_m"));
    EXPECT_NEAR(tree->extras.Get("height_m").GetNumberAsDouble(), dims[0].height_m, 1e-4);
    EXPECT_NEAR(tree->extras.Get("dbh_m").GetNumberAsDouble(), dims[0].dbh_m, 1e-4);
    EXPECT_EQ(tree->extras.Get("species").Get<std::string>(), "oak");
    EXPECT_EQ(tree->extras.Get("sylva_class").Get<std::string>(), "tree");

    // Its clouds: one instanced node, an instance a cloud at the pose's centre and radius.
    const tinygltf::Node* clouds = nullptr;
    for (const auto& n : m.nodes)
        if (n.name.rfind("oak leaf clouds", 0) == 0) clouds = &n;
    ASSERT_NE(clouds, nullptr);
    const auto& ext = clouds->extensions.at("EXT_mesh_gpu_instancing").Get("attributes");
    const int ta = ext.Get("TRANSLATION").GetNumberAsInt(), sa = ext.Get("SCALE").GetNumberAsInt();
    ASSERT_EQ(m.accessors[std::size_t(ta)].count, pose.foliage().size());
    const glm::vec3* t = data_of<glm::vec3>(m, ta);
    const glm::vec3* s = data_of<glm::vec3>(m, sa);
    for (std::size_t c = 0; c < pose.foliage().size(); ++c) {
        EXPECT_LT(glm::distance(t[c], glm::vec3(pose.foliage()[c].centre_radius)), 1e-5f);
        EXPECT_FLOAT_EQ(s[c].x, pose.foliage()[c].centre_radius.w);
    }
    EXPECT_EQ(st.cloud_instances, pose.foliage().size());

    // Materials: bark textured and opaque, leaves masked at 0.5 and two-sided; the images PNG.
    bool bark_seen = false, leaves_seen = false;
    for (const auto& mat : m.materials) {
        if (mat.name == "oak bark") {
            bark_seen = true;
            EXPECT_GE(mat.pbrMetallicRoughness.baseColorTexture.index, 0);
            EXPECT_EQ(mat.alphaMode, "OPAQUE");
        }
        if (mat.name == "oak leaves") {
            leaves_seen = true;
            EXPECT_EQ(mat.alphaMode, "MASK");
            EXPECT_DOUBLE_EQ(mat.alphaCutoff, 0.5);
            EXPECT_TRUE(mat.doubleSided);
        }
    }
    EXPECT_TRUE(bark_seen && leaves_seen);
    for (const auto& img : m.images) {
        EXPECT_EQ(img.mimeType, "image/png");
        EXPECT_GT(img.width, 0);
    }

    // The camera where the frame's is, looking where it looks; the sun along the light.
    const tinygltf::Node* cam = node_named(m, "camera");
    ASSERT_NE(cam, nullptr);
    ASSERT_EQ(m.cameras.size(), 1u);
    EXPECT_NEAR(m.cameras[0].perspective.aspectRatio, 320.0 / 180.0, 1e-5);
    EXPECT_NEAR(m.cameras[0].perspective.yfov, e.plan.cameras.front().lens.fov_rad, 1e-6);
    const glm::mat4 cm = trs_matrix(*cam);
    const glm::mat4 expect = glm::inverse(e.plan.cameras.front().view);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(cm[c][r], expect[c][r], 1e-3f) << c << "," << r;
    const tinygltf::Node* sun = node_named(m, "sun");
    ASSERT_NE(sun, nullptr);
    ASSERT_EQ(m.lights.size(), 1u);
    EXPECT_EQ(m.lights[0].type, "directional");
    const glm::vec3 shines = glm::mat3(trs_matrix(*sun)) * glm::vec3(0.0f, 0.0f, -1.0f);
    EXPECT_GT(glm::dot(shines, -e.plan.spec.light.sun_direction), 0.9999f);
    EXPECT_NE(node_named(m, "terrain"), nullptr);
}

TEST(GltfExport, AForestOfRepresentativesIsInstancedAndFlatIsANodeATree) {
    const std::string scene =
        R"({"seed": 2, "forest": {"trees": 600, "species": [{"name": "birch"}], "season": "winter"}, "image": {"width": 320, "height": 180}})";
    const auto e = export_scene(scene);
    const auto& forest = *e.plan.forest;
    ASSERT_FALSE(forest.prototype.empty()) << "over 500 trees share representatives";
    EXPECT_LE(e.file.stats.tree_meshes, model::kRepresentativesPerSpecies);
    EXPECT_EQ(e.file.stats.tree_instances, 600u);
    // Each representative's node: its members' translations, yaws and scales, and their truth.
    std::size_t members = 0;
    for (const auto& n : e.model.nodes) {
        if (!n.extensions.count("EXT_mesh_gpu_instancing")) continue;
        const auto& attr = n.extensions.at("EXT_mesh_gpu_instancing").Get("attributes");
        const int ta = attr.Get("TRANSLATION").GetNumberAsInt();
        const auto count = e.model.accessors[std::size_t(ta)].count;
        const auto& trees = n.extras.Get("trees");
        ASSERT_EQ(trees.ArrayLen(), count);
        const glm::vec3* t = data_of<glm::vec3>(e.model, ta);
        const glm::vec3* s = data_of<glm::vec3>(e.model, attr.Get("SCALE").GetNumberAsInt());
        for (std::size_t i = 0; i < count; ++i) {
            const int id = trees.Get(int(i)).Get("id").GetNumberAsInt();
            const auto& p = forest.placements[std::size_t(id - 1)];
            EXPECT_LT(glm::distance(t[i], p.position), 1e-4f);
            EXPECT_FLOAT_EQ(s[i].x, p.scale);
        }
        members += count;
    }
    EXPECT_EQ(members, 600u);

    const auto flat = export_scene(R"({"seed": 2, "forest": {"trees": 600, "species": [{"name": "birch"}], "season": "winter"},
                                       "image": {"width": 320, "height": 180}, "output": {"gltf": {"flat": true}}})");
    EXPECT_TRUE(flat.model.extensionsUsed.size() == 1 && flat.model.extensionsUsed[0] == "KHR_lights_punctual");
    std::size_t tree_nodes = 0;
    for (const auto& n : flat.model.nodes) tree_nodes += n.name.rfind("tree ", 0) == 0;
    EXPECT_EQ(tree_nodes, 600u);
    EXPECT_EQ(flat.model.meshes.size(), e.model.meshes.size()) << "nodes share the representatives' meshes";
    // The estimate the admission uses is near the file.
    for (const auto* x : {&e, &flat}) {
        const double est =
            double(gltf::estimate_bytes(test::default_elements(), *x->plan.forest, x->plan.spec, x->plan.cameras.front(), 600, 300));
        EXPECT_NEAR(est / double(x->file.glb.size()), 1.0, 0.2);
    }
}

TEST(GltfExport, AnimatedTreesAreSkinnedToEveryFramesPose) {
    const auto e = export_scene(R"({"seed": 9, "forest": {"trees": 2, "species": [{"name": "birch"}]}, "wind": {"strength": 8},
                                   "image": {"width": 320, "height": 180}, "output": {"frames": 3, "fps": 10}})");
    const tinygltf::Model& m = e.model;
    const auto& forest = *e.plan.forest;
    ASSERT_EQ(e.file.stats.animated_trees, 2u);
    ASSERT_EQ(m.skins.size(), 2u);
    ASSERT_EQ(m.animations.size(), 1u);
    const auto& anim = m.animations[0];
    EXPECT_EQ(anim.channels.size(), 2 * (e.file.stats.joints + e.file.stats.cloud_nodes));
    // Frame 2's pose, recomputed, against the file's joints sampled at frame 2.
    model::PoseInput in = scene::pose_input(forest, e.plan.spec);
    in.time = e.plan.spec.time + 2.0f / e.plan.spec.fps;
    model::FrameInstances pose;
    pose.pose(test::default_elements(), in);
    std::vector<glm::vec3> translation(m.nodes.size());
    std::vector<glm::quat> rotation(m.nodes.size());
    for (const auto& ch : anim.channels) {
        const auto& smp = anim.samplers[std::size_t(ch.sampler)];
        ASSERT_EQ(m.accessors[std::size_t(smp.output)].count, 3u);
        if (ch.target_path == "translation") translation[std::size_t(ch.target_node)] = data_of<glm::vec3>(m, smp.output)[2];
        if (ch.target_path == "rotation") {
            const glm::vec4 q = data_of<glm::vec4>(m, smp.output)[2];
            rotation[std::size_t(ch.target_node)] = glm::quat(q.w, q.x, q.y, q.z);
        }
    }
    for (std::size_t sk = 0; sk < m.skins.size(); ++sk) {
        const tinygltf::Skin& skin = m.skins[sk];
        const tinygltf::Node& root = m.nodes[std::size_t(skin.skeleton)];
        const int id = root.extras.Get("id").GetNumberAsInt();
        const std::size_t t = std::size_t(id - 1);
        const glm::mat4 root_m = trs_matrix(root);
        const glm::mat4* ibm = data_of<glm::mat4>(m, skin.inverseBindMatrices);
        const tinygltf::Node* mesh_node = node_named(m, "tree " + std::to_string(id) + " skinned");
        ASSERT_NE(mesh_node, nullptr);
        const auto& prim = m.meshes[std::size_t(mesh_node->mesh)].primitives.at(0);
        const glm::vec3* bind = data_of<glm::vec3>(m, prim.attributes.at("POSITION"));
        const glm::u16vec4* joints = data_of<glm::u16vec4>(m, prim.attributes.at("JOINTS_0"));
        const glm::vec4* weights = data_of<glm::vec4>(m, prim.attributes.at("WEIGHTS_0"));
        const model::Tree& grown = forest.tree_at(t);
        std::size_t v = 0;
        float worst = 0.0f;
        for (std::size_t i = 0; i < grown.instances.size(); ++i) {
            const model::Element& el = test::default_elements()[grown.instances[i].element];
            const auto& d = pose.instances()[pose.record_of(t, i)];
            for (std::uint32_t k = 0; k < el.mesh.positions.size(); ++k, ++v) {
                glm::vec4 x(0.0f);
                for (int c = 0; c < 4; ++c) {
                    if (weights[v][c] <= 0.0f) continue;
                    const std::size_t jn = std::size_t(skin.joints[joints[v][c]]);
                    const tinygltf::Node& jnode = m.nodes[jn];
                    const glm::mat4 local = glm::translate(glm::mat4(1.0f), translation[jn]) * glm::mat4_cast(rotation[jn]) *
                                            glm::scale(glm::mat4(1.0f), glm::vec3(float(jnode.scale.empty() ? 1.0 : jnode.scale[0])));
                    x += weights[v][c] * (root_m * local * ibm[joints[v][c]] * glm::vec4(bind[v], 1.0f));
                }
                worst = std::max(worst, glm::distance(glm::vec3(x), model::skinned_position(el, d, pose.palette().data(), k)));
            }
        }
        EXPECT_LT(worst, 2e-3f) << "tree " << id << ": the file's skin at frame 2 is the renderer's pose";
    }
}

TEST(GltfExport, RefusedOverItsBoundAndWithLidar) {
    const scene::SceneSpec spec = scene::parse_scene(
        R"({"forest": {"trees": 60}, "image": {"width": 320, "height": 180}, "output": {"format": "glb", "gltf": {"max_mb": 1}}})");
    frame::PlanOptions po;
    frame::Readback rb;
    rb.model = true;
    po.readback = rb;
    try {
        frame::plan_scene(test::cpu_profile(), test::default_elements(), test::default_species(), spec, po);
        FAIL() << "a 60-tree forest is more than 1 MiB";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(e.issues().front().field, "/output/gltf/max_mb");
        EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
    }
    try {
        (void)scene::parse_scene(R"({"lidar": {"scanner": "drone"}, "output": {"format": "glb"}})");
        auto s = scene::parse_scene(R"({"lidar": {"scanner": "drone"}})");
        const auto issues = scene::delivery_issues(s, scene::OutputFormat::Glb, false);
        ASSERT_FALSE(issues.empty());
        EXPECT_EQ(issues.front().field, "/output/format");
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(e.issues().front().field, "/output/format");
    }
}
