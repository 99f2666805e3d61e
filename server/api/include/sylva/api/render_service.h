#pragma once
// The render service (RenderService): scenes planned on HTTP threads, then drawn by one
// render worker from a bounded queue; its options, submissions, outcomes and faults.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "sylva/api/errors.h"
#include "sylva/frame/fault_injection.h"
#include "sylva/frame/renderer.h"
#include "sylva/frame/scene_plan.h"
#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"
#include "sylva/scene/forest_cache.h"
#include "sylva/scene/scene.h"

namespace sylva::api {

using Deadline = std::chrono::steady_clock::time_point;

struct RenderOutcome {
    std::optional<ApiError> error;  // set when no frame was made
    frame::SceneResult result;
    double queue_ms = 0.0;  // waited before the worker took it
    double work_ms = 0.0;   // the worker's time on it: growing, posing, drawing (or scanning, exporting) and reading back
};

// What submit() answers: the outcome to wait for, or why the queue refused the job, as
// decided under the queue's lock: 503 queue_full naming the queue's size, or not_ready (the
// worker not started or failed to start, the device being re-created after a fault, the
// service draining or stopping).
struct Submission {
    std::future<RenderOutcome> outcome;  // valid when accepted
    std::optional<ApiError> refused;
    bool accepted() const { return !refused; }
};

// Faults a test can inject into one job (RenderServiceOptions::fault_injection), armed through
// the renderer's frame::FaultInjection (the decorator the tests' factory installs, or a
// fake) so the job meets them at the call itself: the
// device lost at the frame's submit, device memory exhausted at the job's next allocation
// (a new image size allocates targets), host memory exhausted at submit, and the device
// lost at submit with a shader module that then fails to load when the device is
// re-created. A fault the job never meets answers 500 fault_not_met.
using Fault = frame::Fault;
std::optional<Fault> parse_fault(const std::string& name);  // device_lost, device_memory, host_memory, shader_load

// A scene planned by the service, and whether it was planned before the service began
// draining: a request accepted then is still rendered (draining refuses only new ones).
struct PlannedScene {
    frame::ScenePlan plan;
    scene::Stand stand;  // the stand as planted (the JSON representation reports it)
    bool before_drain = false;
};

struct RenderServiceOptions {
    frame::RendererFactory factory;   // required
    frame::RendererOptions renderer;  // device and validation the factory is asked for
    std::size_t queue = 8;            // jobs waiting (the one being rendered not counted)
    bool fault_injection = false;     // honour submit()'s fault (tests only)
    // After a device fault the worker re-creates the device (and renderer) this long after
    // the failed job, and again after each failed try; not ready meanwhile.
    double recovery_delay_s = 1.0;
    // Admission by cost (frame::admit): requests over the device's budget get 422. The
    // work budget is a third of this deadline.
    double deadline_s = 60.0;
    // Bound of the cache of grown forests that plan() shares across requests (0: off).
    std::size_t tree_cache_bytes = scene::ForestCache::kDefaultCapacityBytes;
};

// One render worker owns the renderer (the device). HTTP threads plan a scene first —
// everything that can refuse it (schema-valid but unknown bark, a tessellation level over
// the device's limit, too many instances, the cost over budget) is decided then, from the
// device's profile known since start-up — and only then submit the plan into a bounded
// queue and wait for the frames; a full queue refuses at once, and a job whose deadline
// passed while it waited is dropped, not rendered. The renderer comes from a
// frame::RendererFactory (Vulkan in the service, a fake in tests), which the worker calls
// again to re-create the device after a fault.
class RenderService {
public:
    // Starts the worker, which makes the renderer (warming every pipeline) before ready()
    // turns true. The assets must outlive the service.
    RenderService(const model::ElementSet& elements, const model::SpeciesLibrary& species, RenderServiceOptions options);
    ~RenderService();  // finishes queued jobs, then stops the worker
    RenderService(const RenderService&) = delete;
    RenderService& operator=(const RenderService&) = delete;

    // Waits until the worker is up (or failed); returns ready().
    bool wait_until_started(std::chrono::milliseconds timeout);
    bool ready() const { return started_ && !failed_ && !draining_ && !device_down_; }
    const model::ElementSet& elements() const { return elements_; }
    const model::SpeciesLibrary& species() const { return species_; }
    // Times the device was re-created after a fault.
    std::size_t recoveries() const { return recoveries_; }
    // The per-request budget (valid once started).
    frame::CostBudget budget() const;
    std::string start_error() const;
    std::string device() const;
    std::string driver() const;
    std::string device_type() const;

    // Plans `spec`, read back as `readback` (image::Delivery::readback), on the calling
    // thread against the device's profile: the error that
    // refuses it (422 invalid_scene or over_budget naming the field, 503 not_ready before
    // the first device is up or once draining, 503 out_of_memory), else nullopt and `plan`
    // is filled.
    std::optional<ApiError> plan(const scene::SceneSpec& spec, const frame::Readback& readback, PlannedScene& plan) const;
    // The admission's prediction for `spec`, planned as plan() does (the forest from the
    // tree cache) but not refused for its cost: `error` when the scene cannot be planned at
    // all, else the cost and, when it is over the budget, the refusal plan() would answer.
    struct Estimate {
        std::optional<ApiError> error;
        frame::CostEstimate cost;
        std::optional<ApiError> refusal;
    };
    Estimate estimate(const scene::SceneSpec& spec, const frame::Readback& readback) const;
    // Refused (Submission::refused) when the queue is full, the service is not ready, or it
    // drains and the plan was made after draining began.
    Submission submit(PlannedScene plan, Deadline deadline, Fault fault = Fault::None);
    // Any other work on the device (the benchmark) as one job of the same queue: `task`
    // runs on the worker with the renderer and the assets; what it throws becomes the
    // outcome's error as for a render. The outcome's result stays empty.
    using Task = std::function<void(frame::Renderer&, const model::ElementSet&, const model::SpeciesLibrary&)>;
    Submission submit_task(Task task, Deadline deadline);
    bool full() const;
    std::size_t queue_depth() const;
    std::size_t in_flight() const { return in_flight_; }
    // The cache of grown forests plan() looks forests up in.
    scene::ForestCacheStats tree_cache_stats() const { return tree_cache_.stats(); }
    // Stop taking jobs; those queued still run.
    void drain() { draining_ = true; }

private:
    struct Job {
        frame::ScenePlan plan;
        Task task;  // set: run it instead of rendering the plan
        Fault fault = Fault::None;
        Deadline deadline;
        std::chrono::steady_clock::time_point queued;
        std::promise<RenderOutcome> promise;
    };
    void run();
    bool create_renderer(std::unique_ptr<frame::Renderer>& renderer);
    Submission enqueue(Job job, bool before_drain);
    // The current device's profile (null before the worker started) and budget, read
    // under the lock: what plan() and estimate() plan against.
    std::pair<std::shared_ptr<const frame::DeviceProfile>, frame::CostBudget> device_snapshot() const;
    RenderOutcome execute(frame::Renderer& renderer, Job& job);

    const model::ElementSet& elements_;
    const model::SpeciesLibrary& species_;
    RenderServiceOptions options_;
    mutable scene::ForestCache tree_cache_;  // thread-safe; plan() fills it
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::condition_variable started_cv_;
    std::deque<Job> queue_;
    bool stop_ = false;
    std::atomic<bool> started_{false}, failed_{false}, draining_{false}, device_down_{false};
    bool shader_fault_pending_ = false;  // worker thread only
    std::atomic<std::size_t> recoveries_{0};
    frame::CostBudget budget_;
    std::shared_ptr<const frame::DeviceProfile> profile_;  // of the current renderer
    std::atomic<std::size_t> in_flight_{0};
    mutable std::atomic<int> planning_{0};  // requests being planned now
    std::string start_error_;
    std::thread worker_;
};

}  // namespace sylva::api
