// `sylva render`: a scene file to PNG, JPEG, WebP, EXR, GIF or a numbered sequence.
#include "render_command.h"

#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>

#include "sylva/frame/scene_plan.h"
#include "sylva/image/output.h"
#include "sylva/render/forest_renderer.h"
#include "sylva/scene/scene.h"

namespace sylva::app {

int report_validation(const render::ForestRenderer& renderer, std::ostream& out) {
    const auto problems = renderer.context().validation_problems();
    for (const auto& p : problems) out << "validation: " << p << "\n";
    return problems.empty() ? 0 : 3;
}

std::string read_input(const std::filesystem::path& p) {
    std::ostringstream s;
    if (p == "-") {
        s << std::cin.rdbuf();
        return s.str();
    }
    std::ifstream in(p, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + p.string());
    s << in.rdbuf();
    return s.str();
}

namespace {

// "frame_%04d.png" → "frame_0007.png"; a name without a %d pattern is returned unchanged.
std::string sequence_name(const std::string& pattern, unsigned i) {
    const auto pct = pattern.find('%');
    if (pct == std::string::npos) return pattern;
    auto d = pattern.find('d', pct);
    int width = 0;
    for (std::size_t k = pct + 1; k < d; ++k) width = width * 10 + (pattern[k] - '0');
    std::string n = std::to_string(i);
    if (static_cast<int>(n.size()) < width) n = std::string(static_cast<std::size_t>(width) - n.size(), '0') + n;
    return pattern.substr(0, pct) + n + pattern.substr(d + 1);
}

bool has_sequence_pattern(const std::string& name) {
    static const std::regex re(R"(%0?[0-9]?d)");
    return std::regex_search(name, re);
}

void write_file(const std::filesystem::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

int cmd_render(const Assets& assets, const RenderOptions& opt, std::ostream& out) {
    scene::SceneSpec spec = scene::parse_scene(read_input(opt.scene));
    if (opt.flat) spec.gltf.flat = true;
    const std::string name = opt.output.string();
    const std::string ext = opt.output.extension().string();
    const scene::OutputFormatInfo* by_name = scene::output_format_by_extension(ext);
    if (!by_name) throw std::invalid_argument("output file must end in " + scene::output_extensions_list() + ", got '" + name + "'");
    if (spec.format != scene::OutputFormat::Unset && spec.format != by_name->value)
        throw std::invalid_argument("the scene's output.format does not match the output file '" + name + "'");
    const image::Delivery delivery = image::deliver(spec, by_name->value, has_sequence_pattern(name));
    const auto made = make_renderer(assets, opt.device, opt.validation);
    render::ForestRenderer& renderer = *made;
    frame::PlanOptions po;
    po.readback = delivery.readback;
    const frame::SceneResult r = frame::render_plan(
        renderer, assets.elements, frame::plan_scene(frame::profile_of(renderer), assets.elements, assets.species, spec, po));
    std::size_t total = 0;
    if (r.model) {
        // The forest itself as glTF binary.
        const auto bytes = image::encode(delivery, r, spec, assets.elements, assets.species);
        write_file(opt.output, bytes);
        const auto& st = r.model->stats;
        out << std::fixed << std::setprecision(1) << "wrote " << name << " (" << st.trees << " trees, " << bytes.size() << " bytes, "
            << (st.instanced ? "instanced" : "flat") << ")\n"
            << "meshes      " << st.tree_meshes << " tree meshes, " << st.tree_instances << " tree instances, " << st.cloud_instances
            << " leaf-cloud instances, " << st.cloud_nodes << " leaf-cloud nodes, " << st.triangles << " triangles stored, " << st.nodes
            << " nodes\n"
            << "animation   " << st.animated_trees << " trees skinned, " << st.joints << " joints, " << st.frames << " frames\n"
            << "time        grow " << r.timings.grow_ms << " ms, pose " << st.pose_ms << " ms, build " << st.build_ms << " ms, write "
            << st.write_ms << " ms\n";
        return 0;
    }
    if (r.scan) {
        // A LiDAR scan: LAS, PLY, or the tar of the scan, its truth and rasters.
        const auto t0 = std::chrono::steady_clock::now();
        const auto bytes = image::encode(delivery, r, spec, assets.elements, assets.species);
        const double encode_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        write_file(opt.output, bytes);
        const auto& st = r.scan->stats;
        out << std::fixed << std::setprecision(1) << "wrote " << name << " (" << st.points << " points, " << bytes.size() << " bytes)\n"
            << "scanner     " << scene::name_of(spec.lidar->scanner) << ", " << st.pulses << " pulses of " << st.sub_rays << " rays, "
            << st.ground_pulses << " with a ground return, " << 100.0 * st.ground_energy << " % of the beam on the ground\n"
            << "trees       " << r.trees << ", elements " << r.elements << "\n"
            << "geometry    " << st.geometry.wood_triangles << " wood triangles, " << st.geometry.clouds << " leaf clouds of "
            << st.geometry.cloud_triangles << " triangles, " << st.geometry.ground_triangles << " ground triangles\n"
            << "time        grow " << r.timings.grow_ms << " ms, pose " << r.timings.pose_ms << " ms, skin " << st.geometry.skin_ms
            << " ms, build " << st.geometry.build_ms << " ms, cast " << st.cast_ms << " ms, scan " << r.scan_ms << " ms in all, encode "
            << encode_ms << " ms\n";
        return 0;
    }
    if (by_name->value == scene::OutputFormat::Tar) {
        // The training-data bundle: every frame of every camera, with its channels and metadata.
        const auto bytes = image::encode(delivery, r, spec, assets.elements, assets.species);
        write_file(opt.output, bytes);
        out << "wrote " << name << " (" << r.frames.size() << " view" << (r.frames.size() == 1 ? "" : "s") << " of " << r.views << " camera"
            << (r.views == 1 ? "" : "s") << ", " << bytes.size() << " bytes)\n"
            << "device      " << r.stats.device << " (" << r.stats.driver << ")\n"
            << "trees       " << r.trees << ", elements " << r.elements << "\n"
            << "frame       " << r.timings.frame_ms << " ms a view (grow " << r.timings.grow_ms << " ms once, pose " << r.timings.pose_ms
            << " ms in all)\n";
        return 0;
    }
    // One file holding every view (gif), or one file a view (numbered when a sequence).
    const std::size_t files = by_name->every_view ? 1 : r.frames.size();
    for (std::size_t i = 0; i < files; ++i) {
        const auto bytes = image::encode(delivery, r, spec, assets.elements, assets.species, i);
        write_file(delivery.sequence ? sequence_name(name, static_cast<unsigned>(i)) : name, bytes);
        total += bytes.size();
    }
    const auto& s = r.stats;
    const auto& img = r.image();
    out << std::fixed << std::setprecision(2) << "wrote " << name << " (" << r.frames.size() << " frame"
        << (r.frames.size() == 1 ? "" : "s") << ", " << img.width << "x" << img.height << ", " << total << " bytes)\n"
        << "device      " << s.device << " (" << s.driver << ")\n"
        << "trees       " << r.trees << ", elements " << r.elements << "; " << s.posed_trees << " by their elements, " << s.far_trees
        << " whole" << (s.far_bake_ms > 0 ? " (baked for " + std::to_string(int(s.far_bake_ms)) + " ms)" : std::string()) << "\n"
        << "batching    " << s.batching << ", " << s.draw_calls << " draw calls, " << s.triangles << " triangles\n"
        << "tessellated " << s.tessellated_instances << " instances, " << s.patches << " patches, " << s.primitives << " primitives"
        << (s.primitives_measured ? " (pipeline statistics)" : " (CPU estimate)") << "\n"
        << "foliage     " << s.foliage_clouds << " leaf clouds, " << s.foliage_triangles << " triangles, " << s.impostor_layers
        << " impostor layers baked\n"
        << "ground      " << s.ground_patches << " terrain patches (" << s.ground_patches * 128 << " triangles), " << s.undergrowth
        << " undergrowth cards\n"
        << "time        grow " << r.timings.grow_ms << " ms, pose " << r.timings.pose_ms << " ms, upload " << s.upload_ms << " ms, render "
        << s.gpu_ms << " ms, readback " << s.readback_ms << " ms\n"
        << "frame       " << r.timings.frame_ms << " ms (pose + upload + draw, mean)\n";
    return opt.validation ? report_validation(renderer, out) : 0;
}

}  // namespace sylva::app
