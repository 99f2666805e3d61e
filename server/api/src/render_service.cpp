#include "sylva/api/render_service.h"

#include "sylva/vk/context.h"
#include "sylva/vk/error.h"

namespace sylva::api {

std::optional<Fault> parse_fault(const std::string& name) {
    if (name == "device_lost") return Fault::DeviceLost;
    if (name == "device_memory") return Fault::DeviceMemory;
    if (name == "host_memory") return Fault::HostMemory;
    if (name == "shader_load") return Fault::ShaderLoad;
    return std::nullopt;
}

RenderService::RenderService(const model::ElementSet& elements, const model::SpeciesLibrary& species,
                             RenderServiceOptions options)
    : elements_(elements), species_(species), options_(std::move(options)) {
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
    return device_;
}
std::string RenderService::driver() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return driver_;
}
std::string RenderService::device_type() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return type_;
}

bool RenderService::full() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size() >= options_.queue;
}

std::size_t RenderService::queue_depth() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
}

render::CostBudget RenderService::budget() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return budget_;
}

std::optional<std::future<RenderOutcome>> RenderService::submit(scene::SceneSpec spec, Deadline deadline, Fault fault) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ready() || stop_ || queue_.size() >= options_.queue) return std::nullopt;
    Job job{std::move(spec), {}, options_.fault_injection ? fault : Fault::None, deadline, std::chrono::steady_clock::now(), {}};
    auto future = job.promise.get_future();
    queue_.push_back(std::move(job));
    ++in_flight_;
    cv_.notify_one();
    return future;
}

std::optional<std::future<RenderOutcome>> RenderService::submit_task(Task task, Deadline deadline) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ready() || stop_ || queue_.size() >= options_.queue) return std::nullopt;
    Job job{{}, std::move(task), Fault::None, deadline, std::chrono::steady_clock::now(), {}};
    auto future = job.promise.get_future();
    queue_.push_back(std::move(job));
    ++in_flight_;
    cv_.notify_one();
    return future;
}

bool RenderService::create_device(std::unique_ptr<vk::Context>& ctx, std::unique_ptr<render::ForestRenderer>& renderer) {
    renderer.reset();
    ctx.reset();
    try {
        ctx = vk::Context::create({options_.device, options_.validation});
        if (shader_fault_pending_) {
            // The renderer about to be built loads its shaders: the first module fails.
            shader_fault_pending_ = false;
            ctx->inject_fault(vk::FaultCall::CreateShaderModule, VK_ERROR_INVALID_SHADER_NV);
        }
        renderer = std::make_unique<render::ForestRenderer>(*ctx, elements_, species_, options_.bark, options_.foliage);
        renderer->prepare_bark();
        std::lock_guard<std::mutex> lock(mutex_);
        device_ = ctx->info().name;
        driver_ = ctx->info().driver;
        type_ = ctx->info().type;
        budget_ = render::default_budget(ctx->info(), options_.deadline_s);
        start_error_.clear();
        return true;
    } catch (const std::exception& e) {
        const bool injected = ctx && ctx->faults_fired() > 0;
        renderer.reset();
        ctx.reset();
        std::lock_guard<std::mutex> lock(mutex_);
        start_error_ = std::string(e.what()) + (injected ? " [injected fault]" : "");
        return false;
    }
}

std::string RenderService::start_error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return start_error_;
}

namespace {

// Arms a job's fault on the device, at the call where the job's work will meet it.
void arm(vk::Context& ctx, Fault fault) {
    switch (fault) {
        case Fault::DeviceLost: ctx.inject_fault(vk::FaultCall::QueueSubmit, VK_ERROR_DEVICE_LOST); break;
        case Fault::DeviceMemory: ctx.inject_fault(vk::FaultCall::AllocateMemory, VK_ERROR_OUT_OF_DEVICE_MEMORY); break;
        case Fault::HostMemory: ctx.inject_fault(vk::FaultCall::QueueSubmit, VK_ERROR_OUT_OF_HOST_MEMORY); break;
        case Fault::ShaderLoad: ctx.inject_fault(vk::FaultCall::QueueSubmit, VK_ERROR_DEVICE_LOST); break;
        case Fault::None: break;
    }
}

const char* error_code(VkResult r) {
    switch (r) {
        case VK_ERROR_DEVICE_LOST: return "device_lost";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "device_out_of_memory";
        case VK_ERROR_OUT_OF_HOST_MEMORY: return "out_of_memory";
        default: return "device_error";
    }
}

}  // namespace

void RenderService::run() {
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<render::ForestRenderer> renderer;
    if (create_device(ctx, renderer)) started_ = true;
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
            if (create_device(ctx, renderer)) {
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
        out.queue_ms = std::chrono::duration<double, std::milli>(now - job.queued).count();
        if (!renderer) {
            out.error = ApiError{503, "device_unavailable", "the render device is not available: " + start_error(), ""};
        } else if (now > job.deadline) {
            out.error = ApiError{503, "deadline_exceeded", "the request waited past its deadline in the render queue", ""};
        } else {
            const std::uint64_t fired = ctx->faults_fired();
            try {
                arm(*ctx, job.fault);
                if (job.fault == Fault::ShaderLoad) shader_fault_pending_ = true;
                const render::CostBudget budget = this->budget();
                if (job.task) job.task(*renderer, elements_, species_);
                else
                    out.result = render::render_scene(*renderer, elements_, species_, job.spec, render::BarkDiagnostic::None,
                                                      options_.admission ? &budget : nullptr);
                if (ctx->fault_armed()) {
                    // The job made no such call: say so rather than let the fault wait for
                    // the next job.
                    ctx->clear_fault();
                    shader_fault_pending_ = false;
                    out.result = {};
                    out.error = ApiError{500, "fault_not_met", "the injected fault's call was not made by this request", ""};
                }
            } catch (const render::OverBudget& e) {
                const auto& i = e.issues().front();
                out.error = ApiError{422, "over_budget", i.message, i.field};
            } catch (const scene::SceneError& e) {
                const auto& i = e.issues().front();
                out.error = ApiError{422, "invalid_scene", i.message, i.field};
            } catch (const vk::VulkanError& e) {
                // Any device error leaves the device in doubt (a frame's state half
                // updated): re-create it.
                device_down_ = true;
                const bool injected = ctx->faults_fired() > fired;
                out.error = ApiError{503, error_code(e.result()),
                                     std::string(e.what()) + (injected ? " [injected fault]" : "") + "; the device is being re-created", ""};
            } catch (const std::bad_alloc&) {
                out.error = ApiError{503, "out_of_memory", "a host allocation failed; the request was dropped", ""};
            } catch (const std::exception& e) {
                out.error = ApiError{500, "internal", e.what(), ""};
            }
            ctx->clear_fault();
        }
        --in_flight_;
        job.promise.set_value(std::move(out));
    }
}

}  // namespace sylva::api
