// `sylva serve` and `sylva health`: the HTTP service on the Vulkan renderer factory, its
// environment variables, signals and draining.
#include "serve_command.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include <httplib.h>
#include <spdlog/spdlog.h>
#include "sylva/render/forest_renderer.h"

namespace sylva::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

long env_number(const char* name, long lo, long hi, long fallback) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (*end != '\0' || n < lo || n > hi)
        throw std::invalid_argument(std::string(name) + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                    "], got '" + v + "'");
    return n;
}

}  // namespace

void apply_environment(http::ServerConfig& c, const std::vector<std::string>& given) {
    auto unset = [&](const char* flag) { return std::find(given.begin(), given.end(), flag) == given.end(); };
    if (unset("--host"))
        if (const char* v = std::getenv("SYLVA_HOST"); v && *v) c.host = v;
    if (unset("--port")) c.port = static_cast<int>(env_number("SYLVA_PORT", 0, 65535, c.port));
    if (unset("--metrics-port")) c.metrics_port = static_cast<int>(env_number("SYLVA_METRICS_PORT", -1, 65535, c.metrics_port));
    if (unset("--workers")) c.http_threads = static_cast<int>(env_number("SYLVA_WORKERS", 1, 256, c.http_threads));
    if (unset("--queue")) c.queue = static_cast<std::size_t>(env_number("SYLVA_QUEUE", 1, 1024, static_cast<long>(c.queue)));
    if (unset("--max-body"))
        c.max_body = static_cast<std::size_t>(env_number("SYLVA_MAX_BODY", 256, 16 << 20, static_cast<long>(c.max_body)));
    if (unset("--request-timeout"))
        c.request_timeout_s = static_cast<int>(env_number("SYLVA_REQUEST_TIMEOUT", 1, 3600, c.request_timeout_s));
    if (unset("--bench-max-seconds"))
        c.bench_max_seconds = double(env_number("SYLVA_BENCH_MAX_SECONDS", 1, 3600, static_cast<long>(c.bench_max_seconds)));
    if (unset("--tree-cache-mb"))
        c.tree_cache_mb = static_cast<std::size_t>(env_number("SYLVA_TREE_CACHE_MB", 0, 1 << 20, static_cast<long>(c.tree_cache_mb)));
    if (unset("--jobs-dir"))
        if (const char* v = std::getenv("SYLVA_JOBS_DIR"); v && *v) c.jobs_dir = v;
    if (unset("--jobs-max")) c.jobs_max = static_cast<std::size_t>(env_number("SYLVA_JOBS_MAX", 0, 10000, static_cast<long>(c.jobs_max)));
    if (unset("--jobs-disk-mb"))
        c.jobs_disk_mb = static_cast<std::size_t>(env_number("SYLVA_JOBS_DISK_MB", 1, 1 << 24, static_cast<long>(c.jobs_disk_mb)));
    if (unset("--job-max-frames"))
        c.job_max_frames =
            static_cast<std::uint64_t>(env_number("SYLVA_JOB_MAX_FRAMES", 1, 10'000'000, static_cast<long>(c.job_max_frames)));
    if (unset("--job-max-work-seconds"))
        c.job_max_work_s = double(env_number("SYLVA_JOB_MAX_WORK_SECONDS", 1, 1'000'000, static_cast<long>(c.job_max_work_s)));
    if (unset("--job-ttl")) c.job_ttl_s = double(env_number("SYLVA_JOB_TTL", 1, 30 * 86400, static_cast<long>(c.job_ttl_s)));
    if (const char* v = std::getenv("SYLVA_API_TOKEN"); v && *v) c.api_token = v;
}

int cmd_serve(const Assets& assets, const http::ServerConfig& config) {
    http::HttpServer server(assets.elements, assets.species, assets.hash(), config,
                            render::vulkan_renderer_factory(assets.elements, assets.species, &assets.bark, &assets.foliage, cache_dir(),
                                                            config.fault_injection));
    const int port = server.bind();
    spdlog::info("sylva {} listening on http://{}:{}{}; queue {}, request timeout {} s, benchmark cap {} s, tree cache {} MiB",
                 SYLVA_VERSION, config.host, port,
                 server.metrics_port() >= 0 ? " (metrics on port " + std::to_string(server.metrics_port()) + ")" : "", config.queue,
                 config.request_timeout_s, config.bench_max_seconds, config.tree_cache_mb);
    if (!server.service().wait_until_started(std::chrono::minutes(2))) {
        spdlog::error("render worker failed to start: {}", server.service().start_error());
        return 1;
    }
    spdlog::info("render worker ready on {} ({}), queue {}, {} HTTP threads", server.service().device(), server.service().driver(),
                 config.queue, config.http_threads);
    if (config.jobs_max == 0) spdlog::info("batch jobs: off (--jobs-max 0); the job routes answer 501, POST /v1/estimate still answers");
    else
        spdlog::info(
            "batch jobs: at most {} held, {} MiB of shards, {} frames and {} s of estimated work a job, kept {} s after they finish",
            config.jobs_max, config.jobs_disk_mb, config.job_max_frames, config.job_max_work_s, config.job_ttl_s);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    std::thread watcher([&] {
        while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        spdlog::info("signal received: draining (no new renders, finishing in-flight ones)");
        server.stop();
    });
    server.listen();
    g_stop = true;
    watcher.join();
    spdlog::info("stopped");
    return 0;
}

LocalService::LocalService(const Assets& assets, http::ServerConfig config) {
    config.port = 0;
    server_ = std::make_unique<http::HttpServer>(assets.elements, assets.species, assets.hash(), config,
                                                 render::vulkan_renderer_factory(assets.elements, assets.species, &assets.bark,
                                                                                 &assets.foliage, cache_dir(), config.fault_injection));
    port_ = server_->bind();
    listener_ = std::thread([this] { server_->listen(); });
    if (!server_->service().wait_until_started(std::chrono::seconds(120))) {
        const std::string why = server_->service().start_error();
        server_->stop();
        listener_.join();
        throw std::runtime_error("the service did not start: " + why);
    }
}

LocalService::~LocalService() {
    server_->stop();
    if (listener_.joinable()) listener_.join();
}

int cmd_health(const std::string& host, int port) {
    httplib::Client client(host, port);
    client.set_connection_timeout(2, 0);
    client.set_read_timeout(2, 0);
    const auto res = client.Get("/healthz");
    return res && res->status == 200 ? 0 : 1;
}

}  // namespace sylva::app
