#pragma once
// Sylva's HTTP service on cpp-httplib: thin handlers over the plain functions of
// sylva_api. One RenderService (one worker) owns the renderer, which the factory makes
// (the Vulkan one in `sylva serve`).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "sylva/api/metrics.h"
#include "sylva/api/render_service.h"
#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}

namespace sylva::http {

struct ServerConfig {
    std::string host = "127.0.0.1";
    int port = 8080;               // 0: any free port (tests)
    int metrics_port = -1;         // >= 0: serve /metrics there instead
    int http_threads = 8;
    std::size_t queue = 8;         // render jobs waiting
    std::size_t max_body = 64 * 1024;
    int request_timeout_s = 60;    // deadline of a render from admission
    int read_timeout_s = 10;
    int write_timeout_s = 30;
    int keep_alive_max = 100;
    int keep_alive_timeout_s = 5;
    double bench_max_seconds = 60; // cap of a POST /v1/benchmark's time budget
    std::size_t tree_cache_mb = 256;  // bound of the cache of grown forests, MiB (0: off)
    std::string api_token;         // empty: /v1/* open
    std::string device;
    bool validation = false;
    // Tests only: honour an X-Sylva-Fault request header (device_lost, device_memory,
    // host_memory, shader_load) on POST /v1/render.
    bool fault_injection = false;
    double recovery_delay_s = 1.0;  // before re-creating the device after a fault
};

class HttpServer {
public:
    HttpServer(const model::ElementSet& elements, const model::SpeciesLibrary& species, std::uint64_t assets_hash,
               ServerConfig config, render::RendererFactory factory);
    ~HttpServer();
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    // Binds the listening socket(s); returns the port (the chosen one when port is 0) or
    // throws std::runtime_error.
    int bind();
    int metrics_port() const { return bound_metrics_port_; }
    // Serves until stop(); returns when in-flight requests are answered.
    void listen();
    // Stop accepting, let in-flight renders finish, make listen() return. Signal-safe to
    // call from a watcher thread.
    void stop();
    api::RenderService& service() { return *service_; }

private:
    void routes();
    // The bearer token of /v1/* (when one is set): false, and 401 answered, without it.
    bool authorized(const httplib::Request& req, httplib::Response& res) const;
    // What refuses a POST once its body is read: the token, the media type, a worker
    // not ready, a full queue. True when it answered.
    bool refuse_post(const httplib::Request& req, httplib::Response& res) const;
    const model::ElementSet& elements_;
    const model::SpeciesLibrary& species_;
    std::uint64_t assets_hash_;
    ServerConfig config_;
    api::Metrics metrics_;
    std::unique_ptr<api::RenderService> service_;
    std::unique_ptr<httplib::Server> server_;
    std::unique_ptr<httplib::Server> metrics_server_;
    int bound_metrics_port_ = -1;
    std::atomic<bool> draining_{false};
};

}  // namespace sylva::http
