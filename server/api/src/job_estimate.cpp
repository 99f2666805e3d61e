// The admission's estimate of a scene or a job, without rendering (see job_store.h).
#include "sylva/api/job_store.h"

#include <algorithm>

#include "job_internal.h"

namespace sylva::api {

using namespace jobs;

namespace jobs {

json error_json(const ApiError& e) { return {{"status", e.status}, {"code", e.code}, {"message", e.message}, {"field", e.field}}; }

// What a frame's bundle takes on disk at most: per view, the PNG and the EXR (RGBA half,
// depth, id and the derived channels; written compressed, counted raw), the masks, the
// per-tree metadata.
std::uint64_t frame_bytes_bound(const scene::SceneSpec& s) {
    const std::uint64_t views = static_cast<std::uint64_t>(s.frames) * std::max<std::size_t>(1, s.cameras.size());
    const std::uint64_t px = static_cast<std::uint64_t>(s.image.width) * s.image.height;
    return views * (px * 24 + 4096 + static_cast<std::uint64_t>(s.forest.trees) * 160) + 1024;
}

std::string too_large_advice() {
    return "render it with `sylva batch` (docs/batch.md), or across nodes with the Kubernetes Indexed Job in deploy/k8s/batch";
}

json estimate_scene_json(const RenderService::Estimate& e, const frame::CostBudget& b, const std::string& device) {
    const auto& c = e.cost;
    return {{"device", device},
            {"frames", c.frames},
            {"device_bytes", c.device_bytes()},
            {"work_s", c.work_ms() / 1000.0},
            {"geometry_s", c.geometry_ms / 1000.0},
            {"fill_s", c.fill_ms / 1000.0},
            {"cpu_s", c.cpu_ms / 1000.0},
            {"triangles", c.primitives},
            {"pixels", c.pixels},
            {"rays", c.rays},
            {"wood_triangles", c.wood_triangles},
            {"gltf_bytes", c.model_bytes},
            {"admitted", !e.refusal.has_value()},
            {"refusal", e.refusal ? error_json(*e.refusal) : json(nullptr)},
            {"budget", {{"device_bytes", b.device_bytes}, {"work_s", b.work_ms / 1000.0}}}};
}

}  // namespace jobs

namespace {
json estimate_job_json(const RenderService& service, const batch::Job& job, const JobStoreOptions& limits);
}  // namespace

std::optional<ApiError> estimate_scene(const RenderService& service, const scene::SceneSpec& spec, const image::Delivery& delivery,
                                       json& out) {
    const auto e = service.estimate(spec, delivery.readback);
    if (e.error) return e.error;
    out = estimate_scene_json(e, service.budget(), service.device());
    out["kind"] = "scene";
    return std::nullopt;
}

std::optional<ApiError> estimate_job(const RenderService& service, const batch::Job& job, const JobStoreOptions& limits, json& out) {
    try {
        out = estimate_job_json(service, job, limits);
    } catch (const FrameError& e) {
        return e.error;
    }
    return std::nullopt;
}

namespace {

json estimate_job_json(const RenderService& service, const batch::Job& job, const JobStoreOptions& limits) {
    // A few frames stand for all: the first, the last and evenly between.
    const std::uint64_t n = std::min<std::uint64_t>(job.frames, 5);
    json frames = json::array();
    double work_s = 0;
    std::uint64_t device_bytes = 0, triangles = 0, disk = 0;
    bool admitted = true;
    for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t k = n == 1 ? 0 : i * (job.frames - 1) / (n - 1);
        scene::SceneSpec spec;
        try {
            spec = job.spec(k);
        } catch (const scene::SceneError& e) {
            throw FrameError({422, "invalid_job", "frame " + std::to_string(k) + ": " + e.issues().front().message,
                              "/scene" + e.issues().front().field});
        }
        const auto e = service.estimate(spec, batch::frame_delivery(spec).readback);
        if (e.error) {
            ApiError err = *e.error;
            err.message = "frame " + std::to_string(k) + ": " + err.message;
            throw FrameError(err);
        }
        json f = estimate_scene_json(e, service.budget(), service.device());
        f["frame"] = k;
        frames.push_back(f);
        work_s += e.cost.work_ms() / 1000.0;
        device_bytes = std::max(device_bytes, e.cost.device_bytes());
        triangles += e.cost.primitives;
        disk = std::max(disk, frame_bytes_bound(spec));
        admitted = admitted && !e.refusal;
    }
    const double per_frame = work_s / static_cast<double>(n);
    const double total = per_frame * static_cast<double>(job.frames);
    const std::uint64_t bytes = disk * job.frames;
    std::string why;
    if (limits.max_jobs == 0) why = "batch jobs are off on this server (--jobs-max 0)";
    else if (job.frames > limits.max_frames) why = std::to_string(job.frames) + " frames, more than " + std::to_string(limits.max_frames);
    else if (total > limits.max_work_s)
        why = "about " + std::to_string(static_cast<long long>(total)) + " s of work, more than " +
              std::to_string(static_cast<long long>(limits.max_work_s));
    else if (bytes > limits.max_bytes)
        why = "up to " + std::to_string(bytes >> 20) + " MiB of shards, more than the store's " + std::to_string(limits.max_bytes >> 20);
    else if (!admitted) why = "a frame over a replica's per-request budget";
    return {{"kind", "job"},
            {"device", service.device()},
            {"frames", job.frames},
            {"shards", job.shards()},
            {"sampled_frames", frames},
            {"work_s_per_frame", per_frame},
            {"work_s", total},
            {"device_bytes", device_bytes},
            {"triangles_per_frame", n ? triangles / n : 0},
            {"disk_bytes_bound", bytes},
            {"admitted", admitted},
            {"http_job",
             {{"accepted", why.empty()},
              {"reason", why.empty() ? json(nullptr) : json(why + ": " + too_large_advice())},
              {"max_frames", limits.max_frames},
              {"max_work_s", limits.max_work_s}}}};
}

}  // namespace

}  // namespace sylva::api
