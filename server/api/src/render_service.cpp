#include "sylva/api/render_service.h"

#include "sylva/vk/context.h"
#include "sylva/vk/error.h"

namespace sylva::api {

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

std::optional<std::future<RenderOutcome>> RenderService::submit(scene::SceneSpec spec, Deadline deadline) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ready() || stop_ || queue_.size() >= options_.queue) return std::nullopt;
    Job job{std::move(spec), {}, deadline, std::chrono::steady_clock::now(), {}};
    auto future = job.promise.get_future();
    queue_.push_back(std::move(job));
    ++in_flight_;
    cv_.notify_one();
    return future;
}

std::optional<std::future<RenderOutcome>> RenderService::submit_task(Task task, Deadline deadline) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!ready() || stop_ || queue_.size() >= options_.queue) return std::nullopt;
    Job job{{}, std::move(task), deadline, std::chrono::steady_clock::now(), {}};
    auto future = job.promise.get_future();
    queue_.push_back(std::move(job));
    ++in_flight_;
    cv_.notify_one();
    return future;
}

void RenderService::run() {
    std::unique_ptr<vk::Context> ctx;
    std::unique_ptr<render::ForestRenderer> renderer;
    try {
        ctx = vk::Context::create({options_.device, options_.validation});
        renderer = std::make_unique<render::ForestRenderer>(*ctx, elements_, species_, options_.bark, options_.foliage);
        renderer->prepare_bark();
        std::lock_guard<std::mutex> lock(mutex_);
        device_ = ctx->info().name;
        driver_ = ctx->info().driver;
        type_ = ctx->info().type;
        started_ = true;
    } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        start_error_ = e.what();
        failed_ = true;
    }
    started_cv_.notify_all();

    for (;;) {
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
            out.error = ApiError{503, "device_unavailable", "the render device is not available: " + start_error_, ""};
        } else if (now > job.deadline) {
            out.error = ApiError{503, "deadline_exceeded", "the request waited past its deadline in the render queue", ""};
        } else if (device_lost_) {
            out.error = ApiError{503, "device_lost", "the Vulkan device was lost; the service is not ready", ""};
        } else {
            try {
                if (job.task) job.task(*renderer, elements_, species_);
                else out.result = render::render_scene(*renderer, elements_, species_, job.spec);
            } catch (const scene::SceneError& e) {
                const auto& i = e.issues().front();
                out.error = ApiError{422, "invalid_scene", i.message, i.field};
            } catch (const vk::VulkanError& e) {
                if (e.device_lost()) device_lost_ = true;
                out.error = ApiError{503, e.device_lost() ? "device_lost" : "device_error", e.what(), ""};
            } catch (const std::exception& e) {
                out.error = ApiError{500, "internal", e.what(), ""};
            }
        }
        --in_flight_;
        job.promise.set_value(std::move(out));
    }
}

}  // namespace sylva::api
