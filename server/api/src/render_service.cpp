// The render queue and its worker: planning on the caller's thread, the bounded queue,
// deadlines, the renderer's creation and re-creation after device faults, and the
// translation of failures into API errors (see render_service.h).
#include "sylva/api/render_service.h"

namespace sylva::api {

std::optional<Fault> parse_fault(const std::string& name) {
    if (name == "device_lost") return Fault::DeviceLost;
    if (name == "device_memory") return Fault::DeviceMemory;
    if (name == "host_memory") return Fault::HostMemory;
    if (name == "shader_load") return Fault::ShaderLoad;
    return std::nullopt;
}

RenderService::RenderService(const model::ElementSet& elements, const model::SpeciesLibrary& species, RenderServiceOptions options)
    : elements_(elements), species_(species), options_(std::move(options)), tree_cache_(options_.tree_cache_bytes) {
    if (!options_.factory) throw std::invalid_argument("RenderService needs a renderer factory");
    worker_ = std::thread([this] { run(); });
}

RenderService::~RenderService() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
}

bool RenderService::wait_until_started(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    started_cv_.wait_for(lock, timeout, [&] { return started_ || failed_; });
    return ready();
}

std::string RenderService::device() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return profile_ ? profile_->caps.name : std::string();
}
std::string RenderService::driver() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return profile_ ? profile_->caps.driver : std::string();
}
std::string RenderService::device_type() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return profile_ ? profile_->caps.type : std::string();
}

bool RenderService::full() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return in_flight_ >= options_.queue + 1;
}

std::size_t RenderService::queue_depth() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
}

frame::CostBudget RenderService::budget() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return budget_;
}

std::string RenderService::start_error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return start_error_;
}

std::pair<std::shared_ptr<const frame::DeviceProfile>, frame::CostBudget> RenderService::device_snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {profile_, budget_};
}

std::optional<ApiError> RenderService::plan(const scene::SceneSpec& spec, const frame::Readback& readback, PlannedScene& out) const {
    out.before_drain = !draining_;
    if (draining_) return ApiError{503, "not_ready", "the service is draining", ""};
    const auto [profile, budget] = device_snapshot();
    if (!profile) return ApiError{503, "not_ready", "the render worker is not ready", ""};
    // The first frame is posed with every core when this request is the only work — no
    // other request planning, nothing queued or rendering — and on this thread alone
    // otherwise: request threads run side by side, and a thread team each would take the
    // cores from the render worker (1000 trees: 121 ms posed on one thread, about half on two).
    struct Planning {
        std::atomic<int>& n;
        int now;
        explicit Planning(std::atomic<int>& c) : n(c), now(++c) {}
        ~Planning() { --n; }
    } planning(planning_);
    const bool alone = planning.now == 1 && in_flight_ == 0;  // in flight: queued or rendering
    try {
        // The forest comes from the tree cache when an earlier request grew it.
        frame::PlanOptions po;
        po.readback = readback;
        po.budget = &budget;
        po.pose_threads = alone ? 0 : 1;
        po.tree_cache = &tree_cache_;
        out.plan = frame::plan_scene(*profile, elements_, species_, spec, po);
        out.stand = scene::describe_stand(out.plan.spec, *out.plan.forest, species_);
    } catch (const frame::OverBudget& e) {
        const auto& i = e.issues().front();
        return ApiError{422, "over_budget", i.message, i.field};
    } catch (const scene::SceneError& e) {
        const auto& i = e.issues().front();
        return ApiError{422, "invalid_scene", i.message, i.field};
    } catch (const std::bad_alloc&) {
        return ApiError{503, "out_of_memory", "a host allocation failed; the request was dropped", ""};
    }
    return std::nullopt;
}

RenderService::Estimate RenderService::estimate(const scene::SceneSpec& spec, const frame::Readback& readback) const {
    Estimate out;
    const auto [profile, budget] = device_snapshot();
    if (!profile) {
        out.error = ApiError{503, "not_ready", "the render worker is not ready", ""};
        return out;
    }
    try {
        frame::PlanOptions po;
        po.readback = readback;
        po.pose_threads = 1;
        po.tree_cache = &tree_cache_;
        const frame::ScenePlan plan = frame::plan_scene(*profile, elements_, species_, spec, po);
        out.cost = plan.cost;
        frame::admit(plan.cost, budget, profile->caps.name);
    } catch (const frame::OverBudget& e) {
        const auto& i = e.issues().front();
        out.refusal = ApiError{422, "over_budget", i.message, i.field};
    } catch (const scene::SceneError& e) {
        const auto& i = e.issues().front();
        out.error = ApiError{422, "invalid_scene", i.message, i.field};
    } catch (const std::bad_alloc&) {
        out.error = ApiError{503, "out_of_memory", "a host allocation failed; the estimate was dropped", ""};
    }
    return out;
}

Submission RenderService::enqueue(Job job, bool before_drain) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto refuse = [](const char* code, std::string message) {
        Submission refused;
        refused.refused = ApiError{503, code, std::move(message), ""};
        return refused;
    };
    if (stop_) return refuse("not_ready", "the service is stopping");
    if (failed_) return refuse("not_ready", "the render worker failed to start: " + start_error_);
    if (!started_) return refuse("not_ready", "the render worker is not ready");
    if (device_down_) return refuse("not_ready", "the render device is being re-created after a fault");
    if (draining_ && !before_drain) return refuse("not_ready", "the service is draining");
    // Capacity is jobs in the service (waiting or rendering) against queue + 1, not the
    // queue's length: the worker gives a job's slot back before it answers, so a client
    // that has its answer never finds its old job still counted, whether or not the
    // worker has taken the next one off the queue yet.
    if (in_flight_ >= options_.queue + 1)
        return refuse("queue_full", "the render queue is full (" + std::to_string(options_.queue) + " jobs)");
    job.queued = std::chrono::steady_clock::now();
    Submission accepted;
    accepted.outcome = job.promise.get_future();
    queue_.push_back(std::move(job));
    ++in_flight_;
    cv_.notify_one();
    return accepted;
}

Submission RenderService::submit(PlannedScene plan, Deadline deadline, Fault fault) {
    Job job;
    job.plan = std::move(plan.plan);
    job.fault = options_.fault_injection ? fault : Fault::None;
    job.deadline = deadline;
    return enqueue(std::move(job), plan.before_drain);
}

Submission RenderService::submit_task(Task task, Deadline deadline) {
    Job job;
    job.task = std::move(task);
    job.deadline = deadline;
    return enqueue(std::move(job), false);
}

bool RenderService::create_renderer(std::unique_ptr<frame::Renderer>& renderer) {
    renderer.reset();
    frame::RendererOptions ro = options_.renderer;
    ro.fail_shader_load = shader_fault_pending_;
    shader_fault_pending_ = false;
    try {
        renderer = options_.factory(ro);
        auto profile = std::make_shared<const frame::DeviceProfile>(frame::profile_of(*renderer));
        std::lock_guard<std::mutex> lock(mutex_);
        budget_ = frame::default_budget(profile->caps, options_.deadline_s);
        profile_ = std::move(profile);
        start_error_.clear();
        return true;
    } catch (const std::exception& e) {
        renderer.reset();
        std::lock_guard<std::mutex> lock(mutex_);
        start_error_ = e.what();
        return false;
    }
}

RenderOutcome RenderService::execute(frame::Renderer& renderer, Job& job) {
    RenderOutcome out;
    // Faults are armed through the test's decorator (or fake) when the renderer is one.
    frame::FaultInjection* faults = job.fault != Fault::None ? dynamic_cast<frame::FaultInjection*>(&renderer) : nullptr;
    const std::uint64_t fired = faults ? faults->faults_fired() : 0;
    try {
        if (faults) {
            faults->arm_fault(job.fault);
            if (job.fault == Fault::ShaderLoad) shader_fault_pending_ = true;
        }
        if (job.task) job.task(renderer, elements_, species_);
        else out.result = frame::render_plan(renderer, elements_, std::move(job.plan));
        if (faults && faults->fault_armed()) {
            // The job made no such call: say so rather than let the fault wait for the
            // next job.
            faults->clear_fault();
            shader_fault_pending_ = false;
            out.result = {};
            out.error = ApiError{500, "fault_not_met", "the injected fault's call was not made by this request", ""};
        }
    } catch (const frame::OverBudget& e) {
        const auto& i = e.issues().front();
        out.error = ApiError{422, "over_budget", i.message, i.field};
    } catch (const scene::SceneError& e) {
        const auto& i = e.issues().front();
        out.error = ApiError{422, "invalid_scene", i.message, i.field};
    } catch (const frame::DeviceError& e) {
        // Any device error leaves the device in doubt (a frame's state half updated):
        // re-create it.
        device_down_ = true;
        const bool injected = faults && faults->faults_fired() > fired;
        out.error = ApiError{503, frame::to_string(e.kind()),
                             std::string(e.what()) + (injected ? " [injected fault]" : "") + "; the device is being re-created", ""};
    } catch (const std::bad_alloc&) {
        out.error = ApiError{503, "out_of_memory", "a host allocation failed; the request was dropped", ""};
    } catch (const std::exception& e) {
        out.error = ApiError{500, "internal", e.what(), ""};
    }
    if (faults) faults->clear_fault();
    return out;
}

void RenderService::run() {
    std::unique_ptr<frame::Renderer> renderer;
    if (create_renderer(renderer)) started_ = true;
    else failed_ = true;
    started_cv_.notify_all();

    for (;;) {
        // After a device fault: re-create the device, after a delay, until it works (or
        // the service stops). Not ready meanwhile; queued jobs wait.
        while (device_down_) {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait_for(lock, std::chrono::duration<double>(options_.recovery_delay_s), [&] { return stop_; });
            if (stop_) break;
            lock.unlock();
            if (create_renderer(renderer)) {
                ++recoveries_;
                device_down_ = false;
            }
        }
        Job job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
            if (queue_.empty()) return;  // stop requested and nothing left
            job = std::move(queue_.front());
            queue_.pop_front();
        }
        RenderOutcome out;
        const auto now = std::chrono::steady_clock::now();
        if (!renderer) {
            out.error = ApiError{503, "device_unavailable", "the render device is not available: " + start_error(), ""};
        } else if (now > job.deadline) {
            out.error = ApiError{503, "deadline_exceeded", "the request waited past its deadline in the render queue", ""};
        } else {
            out = execute(*renderer, job);
            out.work_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - now).count();
        }
        out.queue_ms = std::chrono::duration<double, std::milli>(now - job.queued).count();
        {
            // The slot is free before the answer is: see enqueue().
            std::lock_guard<std::mutex> lock(mutex_);
            --in_flight_;
        }
        job.promise.set_value(std::move(out));
    }
}

}  // namespace sylva::api
