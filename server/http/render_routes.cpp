// POST /v1/render: a scene parsed, negotiated and planned, queued, rendered and encoded;
// the answer's Server-Timing and X-Sylva-* headers, or the JSON envelope.
#include <algorithm>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "route_support.h"
#include "sylva/api/etag.h"
#include "sylva/api/negotiate.h"
#include "sylva/api/util.h"
#include "sylva/image/encode.h"
#include "sylva/image/output.h"
#include "sylva/model/json_text.h"
#include "sylva/scene/forest_cache.h"
#include "sylva/scene/scene.h"

namespace sylva::http {

namespace {

// Server-Timing's description of the grow phase: how the tree cache found the forest.
std::string grow_desc(scene::CacheOutcome o) {
    if (o == scene::CacheOutcome::Hit) return ";desc=\"cache hit\"";
    if (o == scene::CacheOutcome::Shared) return ";desc=\"cache shared\"";
    if (o == scene::CacheOutcome::Miss) return ";desc=\"cache miss\"";
    return "";
}

// Server-Timing: the named phases of one answer, in order, and `total` (from the request's
// arrival to its answer ready); the worker's time outside the named phases is `other`, so
// the phases before total add up to it (the page shows total as the picture's one timing).
class ServerTiming {
public:
    void add(const char* name, double dur_ms, const std::string& desc = {}) {
        if (!text_.empty()) text_ += ", ";
        text_ += name;
        text_ += ";dur=";
        text_ += fmt_ms(dur_ms);
        text_ += desc;
    }
    // The worker's time beyond the phases named (culling, recording, waits; with several
    // views, every view but the last one's upload, draw and readback).
    void other(double other_ms, std::size_t views) {
        std::string desc;  // built by appends: GCC 12's -Wrestrict misfires on operator+ here
        if (views > 1) {
            desc = ";desc=\"";
            desc += std::to_string(views - 1);
            desc += " more views drawn\"";
        }
        add("other", other_ms, desc);
    }
    std::string finish(double total_ms) {
        add("total", total_ms);
        return text_;
    }

private:
    std::string text_;
};

double beyond(double work_ms, double named_ms) { return std::max(0.0, work_ms - named_ms); }

// The stand as planted (to audit the randomisation): the JSON representation's `stand`, and
// every picture's X-Sylva-Stand header.
nlohmann::json stand_json(const scene::Stand& stand) {
    nlohmann::json per_species = nlohmann::json::array();
    for (const auto& share : stand.species)
        per_species.push_back({{"name", share.name},
                               {"trees", share.trees},
                               {"suppressed", share.suppressed},
                               {"height_m", nlohmann::json::array({share.min_height_m, share.max_height_m})},
                               {"leaf_area_m2", share.leaf_area_m2}});
    return {{"area_ha", stand.area_ha},
            {"stems_per_ha", stand.stems_per_ha},
            {"leaf_area_m2", stand.leaf_area_m2},
            {"leaf_area_index", stand.leaf_area_index},
            {"species", per_species}};
}

}  // namespace

namespace {

// POST /v1/render and /v1/export: the scene answered in the negotiated format (export: glb).
void answer_scene(const RouteContext& ctx, const Request& req, Response& res, bool export_route) {
    const auto deadline = request_start() + std::chrono::seconds(ctx.config.request_timeout_s);
    scene::SceneSpec spec;
    try {
        spec = scene::parse_scene(req.body);
        if (export_route && spec.format == scene::OutputFormat::Unset) spec.format = scene::OutputFormat::Glb;
        if (export_route && spec.format != scene::OutputFormat::Glb)
            throw scene::SceneError("/output/format", "POST /v1/export answers glb; leave output.format out or set it to glb");
    } catch (const scene::SceneError& e) {
        send_error(res, api::request_error(e));
        return;
    }
    res.set_header("Vary", "Accept");
    // The representation: output.format, else the Accept header; then the delivery,
    // refused (422) for a scene the format cannot hold.
    const bool animated = std::uint64_t(spec.frames) * spec.cameras.size() > 1;
    const bool scan = spec.lidar.has_value();
    const auto rep = api::negotiate(spec.format, req.get_header_value("Accept"), animated, scan);
    if (!rep) {
        send_error(res, {406, "not_acceptable",
                         "Accept allows none of " + api::acceptable_types(animated, scan) + ": '" +
                             model::printable(req.get_header_value("Accept")) + "'",
                         ""});
        return;
    }
    image::Delivery delivery;
    try {
        delivery = image::deliver(spec, rep->format);
        delivery.envelope = rep->envelope;
    } catch (const scene::SceneError& e) {
        send_error(res, api::request_error(e));
        return;
    }
    const std::string etag = api::make_etag(spec.canonical, *rep, ctx.service.device(), ctx.version, ctx.assets_hash);
    res.set_header("ETag", etag);
    if (api::if_none_match(req.get_header_value("If-None-Match"), etag)) {
        res.status = 304;
        return;
    }
    const auto t_parsed = Clock::now();
    api::Fault fault = api::Fault::None;
    if (ctx.config.fault_injection && req.has_header("X-Sylva-Fault")) {
        const auto f = api::parse_fault(req.get_header_value("X-Sylva-Fault"));
        if (!f) {
            send_error(res, {400, "bad_fault", "X-Sylva-Fault must be device_lost, device_memory, host_memory or shader_load", ""});
            return;
        }
        fault = *f;
    }
    // Everything that can refuse the scene is decided here, before it is queued.
    api::PlannedScene plan;
    if (const auto refused = ctx.service.plan(spec, delivery.readback, plan)) {
        if (refused->status == 503) res.set_header("Retry-After", "1");
        send_error(res, *refused);
        return;
    }
    const scene::Stand stand = plan.stand;
    const auto t_planned = Clock::now();
    // Planning grows the forest and poses its first frame: those are reported as grow and
    // pose, so plan and other count the rest.
    const double in_plan = plan.plan.grow_ms + plan.plan.first_pose_ms;
    auto submitted = ctx.service.submit(std::move(plan), deadline, fault);
    api::RenderOutcome out;
    if (!await_outcome(submitted, res, out)) return;
    const auto& r = out.result;
    ServerTiming timing;
    timing.add("parse", ms(request_start(), t_parsed));
    const double plan_ms = std::max(0.0, ms(t_parsed, t_planned) - in_plan);
    timing.add("plan", plan_ms);
    timing.add("queue", out.queue_ms);
    const auto t_enc = Clock::now();
    std::vector<unsigned char> bytes;
    try {
        bytes = image::encode(delivery, r, spec, ctx.service.elements(), ctx.service.species());
    } catch (const std::exception& e) {
        send_error(res, {500, "encode_failed", e.what(), ""});
        return;
    }
    const double encode_ms = ms(t_enc, Clock::now());
    if (r.model) {
        // The forest as glTF: its phases (the export's posing and building, the container).
        const auto& st = r.model->stats;
        timing.add("grow", r.timings.grow_ms, grow_desc(r.tree_cache));
        timing.add("pose", r.timings.pose_ms);
        timing.add("build", st.build_ms);
        timing.other(beyond(out.work_ms + in_plan, r.timings.grow_ms + r.timings.pose_ms + st.build_ms + st.write_ms), 1);
        timing.add("encode", st.write_ms + encode_ms);
        res.set_header("Server-Timing", timing.finish(ms(request_start(), Clock::now())));
        res.set_header("X-Sylva-Trees", std::to_string(st.trees));
        res.set_header("X-Sylva-Nodes", std::to_string(st.nodes));
        res.set_header("X-Sylva-Animated-Trees", std::to_string(st.animated_trees));
        res.set_content(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), std::string(delivery.media_type()));
        return;
    }
    if (r.scan) {
        // A LiDAR scan: its phases (the scan: skinning, Embree's build, casting, rasters).
        const auto& st = r.scan->stats;
        timing.add("grow", r.timings.grow_ms, grow_desc(r.tree_cache));
        timing.add("pose", r.timings.pose_ms);
        timing.add("scan", r.scan_ms);
        timing.other(beyond(out.work_ms + in_plan, r.timings.grow_ms + r.timings.pose_ms + r.scan_ms), 1);
        timing.add("encode", encode_ms);
        res.set_header("Server-Timing", timing.finish(ms(request_start(), Clock::now())));
        res.set_header("X-Sylva-Points", std::to_string(st.points));
        res.set_header("X-Sylva-Pulses", std::to_string(st.pulses));
        res.set_header("X-Sylva-Rays", std::to_string(st.rays));
        res.set_content(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), std::string(delivery.media_type()));
        return;
    }
    const double frame_ms = r.timings.frame_ms;
    ctx.metrics.frame(r.stats.gpu_ms / 1000.0);
    timing.add("grow", r.timings.grow_ms, grow_desc(r.tree_cache));
    timing.add("pose", r.timings.pose_ms);
    timing.add("upload", r.stats.upload_ms);
    timing.add("render", r.stats.gpu_ms);
    timing.add("readback", r.stats.readback_ms);
    const double other_ms =
        beyond(out.work_ms + in_plan, r.timings.grow_ms + r.timings.pose_ms + r.stats.upload_ms + r.stats.gpu_ms + r.stats.readback_ms);
    timing.other(other_ms, r.frames.size());
    timing.add("encode", encode_ms);
    const double total_ms = ms(request_start(), Clock::now());
    res.set_header("Server-Timing", timing.finish(total_ms));
    res.set_header("X-Sylva-Frame-Ms", fmt_ms(frame_ms));
    res.set_header("X-Sylva-FPS", fmt_ms(frame_ms > 0 ? 1000.0 / frame_ms : 0.0));
    res.set_header("X-Sylva-Device", r.stats.device);
    res.set_header("X-Sylva-Draw-Calls", std::to_string(r.stats.draw_calls));
    res.set_header("X-Sylva-Triangles", std::to_string(r.stats.triangles));
    res.set_header("X-Sylva-Patches", std::to_string(r.stats.patches));
    res.set_header("X-Sylva-Stand", stand_json(stand).dump());
    if (delivery.envelope) {
        nlohmann::json j = {{"image",
                             {{"content_type", delivery.info().media_type},
                              {"width", r.image().width},
                              {"height", r.image().height},
                              {"frames", r.frames.size()},
                              {"base64", api::base64_encode({reinterpret_cast<const char*>(bytes.data()), bytes.size()})}}},
                            {"metrics",
                             {{"device", r.stats.device},
                              {"driver", r.stats.driver},
                              {"batching", r.stats.batching},
                              {"trees", r.trees},
                              {"elements", r.elements},
                              {"instances", r.stats.instances},
                              {"draw_calls", r.stats.draw_calls},
                              {"triangles", r.stats.triangles},
                              {"tessellated_instances", r.stats.tessellated_instances},
                              {"patches", r.stats.patches},
                              {"primitives", r.stats.primitives},
                              {"primitives_measured", r.stats.primitives_measured},
                              {"foliage_clouds", r.stats.foliage_clouds},
                              {"foliage_triangles", r.stats.foliage_triangles},
                              {"impostor_layers", r.stats.impostor_layers},
                              {"frame_ms", frame_ms},
                              {"fps", frame_ms > 0 ? 1000.0 / frame_ms : 0.0},
                              {"frames", r.frames.size()},
                              {"tree_cache", scene::to_string(r.tree_cache)},
                              {"timings_ms",
                               {{"parse", ms(request_start(), t_parsed)},
                                {"plan", plan_ms},
                                {"queue", out.queue_ms},
                                {"grow", r.timings.grow_ms},
                                {"pose", r.timings.pose_ms},
                                {"upload", r.stats.upload_ms},
                                {"render", r.stats.gpu_ms},
                                {"readback", r.stats.readback_ms},
                                {"other", other_ms},
                                {"encode", encode_ms},
                                {"total", total_ms}}}}},
                            {"version", ctx.version},
                            {"assets", ctx.assets}};
        j["stand"] = stand_json(stand);
        res.set_content(j.dump(), "application/json");
    } else {
        res.set_content(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), std::string(delivery.media_type()));
    }
}

}  // namespace

void render_scene(const RouteContext& ctx, const Request& req, Response& res) { answer_scene(ctx, req, res, false); }
void export_forest(const RouteContext& ctx, const Request& req, Response& res) { answer_scene(ctx, req, res, true); }

}  // namespace sylva::http
