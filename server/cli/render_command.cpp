#include "render_command.h"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "sylva/image/encode.h"
#include "sylva/render/render_scene.h"
#include "sylva/scene/scene.h"
#include "sylva/vk/context.h"

namespace sylva::app {

namespace {
std::string read_all(const std::filesystem::path& p) {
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
}  // namespace

int cmd_render(const Assets& assets, const RenderOptions& opt, std::ostream& out) {
    scene::SceneSpec spec = scene::parse_scene(read_all(opt.scene));
    const std::string ext = opt.output.extension().string();
    scene::OutputFormat by_name = ext == ".exr" ? scene::OutputFormat::Exr
                                  : ext == ".png" ? scene::OutputFormat::Png
                                                  : scene::OutputFormat::Unset;
    if (by_name == scene::OutputFormat::Unset)
        throw std::invalid_argument("output file must end in .png or .exr, got '" + opt.output.string() + "'");
    if (spec.format != scene::OutputFormat::Unset && spec.format != by_name)
        throw std::invalid_argument("the scene asks for " + std::string(spec.format == scene::OutputFormat::Exr ? "exr" : "png") +
                                    " but the output file is " + ext);
    if (by_name == scene::OutputFormat::Exr && spec.image.msaa != 1)
        throw scene::SceneError("/image/msaa", "must be 1 for exr output");

    auto ctx = vk::Context::create({opt.device, opt.validation});
    render::ForestRenderer renderer(*ctx, assets.elements, assets.species);
    const render::SceneResult r = render::render_scene(renderer, assets.elements, assets.species, spec);
    const auto bytes = by_name == scene::OutputFormat::Exr ? image::encode_exr(r.image)
                                                           : image::encode_png(r.image, spec.image.exposure);
    std::ofstream f(opt.output, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write " + opt.output.string());
    const auto& s = r.stats;
    out << std::fixed << std::setprecision(2) << "wrote " << opt.output.string() << " (" << r.image.width << "x"
        << r.image.height << ", " << bytes.size() << " bytes)\n"
        << "device      " << s.device << " (" << s.driver << ")\n"
        << "trees       " << r.trees << ", elements " << r.elements << "\n"
        << "batching    " << s.batching << ", " << s.draw_calls << " draw calls, " << s.triangles << " triangles\n"
        << "time        grow " << r.timings.grow_ms << " ms, pose " << r.timings.pose_ms << " ms, upload "
        << s.upload_ms << " ms, render " << s.gpu_ms << " ms, readback " << s.readback_ms << " ms\n";
    if (opt.validation) {
        const auto problems = ctx->validation_problems();
        for (const auto& p : problems) out << "validation: " << p << "\n";
        if (!problems.empty()) return 3;
    }
    return 0;
}

}  // namespace sylva::app
