// `sylva bench`: the benchmark on this machine's device, its reports written out.
#include "bench_command.h"

#include <cstdio>
#include <fstream>

#include "sylva/bench/benchmark.h"
#include "sylva/render/forest_renderer.h"
#include "sylva/vk/context.h"

namespace sylva::app {

int cmd_bench(const Assets& assets, const BenchCommandOptions& c, std::ostream& out) {
    nlohmann::json body{{"counts", c.counts}, {"frames", c.frames}, {"width", c.width}, {"height", c.height},
                        {"foliage", c.foliage}, {"batching", c.batching}, {"ablations", c.ablations}, {"fixed_camera", !c.no_fixed_camera},
                        {"time_budget_s", c.time_budget_s}};
    try {
        body["quality"] = nlohmann::json::parse(c.quality);
    } catch (const nlohmann::json::parse_error& e) {
        throw scene::SceneError("/quality", std::string("--quality is not JSON: ") + e.what());
    }
    bench::Options o = bench::parse_options(body, 3600.0);
    o.no_lod_max_trees = c.no_lod_max_trees;
    auto ctx = vk::Context::create({c.device, false});
    render::ForestRenderer renderer(*ctx, assets.elements, assets.species, &assets.bark, &assets.foliage,
                                    render::pipeline_cache_file(cache_dir(), ctx->info()));
    renderer.prepare_bark();
    const auto& su = renderer.startup();
    std::fprintf(stderr, "sylva bench: %s, %u×%u, %u frames a row, budget %.0f s\n", ctx->info().name.c_str(), o.width, o.height,
                 o.frames, o.time_budget_s);
    std::fprintf(stderr, "  renderer ready in %.0f ms (warm-up frames %.0f ms; pipeline cache %zu bytes loaded, %zu saved)\n",
                 su.build_ms, su.warmup_ms, su.pipeline_cache_loaded, su.pipeline_cache_saved);
    const auto report = bench::run(renderer, assets.elements, assets.species, o, [](const bench::VariantResult& v, const bench::Row& r) {
        if (r.reached)
            std::fprintf(stderr, "  %-16s %5u trees: %8.2f FPS (%.1f ms a frame, %llu elements, %llu draw calls)\n",
                         v.variant.name.c_str(), r.trees, r.fps, r.frame_ms_mean, static_cast<unsigned long long>(r.elements),
                         static_cast<unsigned long long>(r.draw_calls));
        else
            std::fprintf(stderr, "  %-16s %5u trees: not reached within the time budget\n", v.variant.name.c_str(), r.trees);
    });
    auto write = [](const std::string& file, const std::string& text) {
        std::ofstream f(file, std::ios::binary);
        f << text;
        if (!f) throw std::runtime_error("cannot write " + file);
    };
    const std::string json = bench::to_json(report).dump(2) + "\n";
    if (c.json == "-") out << json;
    else if (!c.json.empty()) write(c.json, json);
    if (!c.svg.empty()) write(c.svg, bench::to_svg(report));
    const std::string md = bench::to_markdown(report);
    if (!c.markdown.empty()) write(c.markdown, md);
    if (c.json != "-") out << md;
    return 0;
}

}  // namespace sylva::app
