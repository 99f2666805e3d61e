#pragma once
// What the route families share: the context their handlers read, error answers, the wait
// for a queued job, admission (the pre-routing checks, refuse_post, the bearer token) and
// Server-Timing numbers; and the handlers of the table (routes.cpp), one family a file.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "http_server.h"
#include "routes.h"
#include "sylva/api/errors.h"

namespace sylva::http {

using Clock = std::chrono::steady_clock;

// The server's parts a handler reads (HttpServer owns them; made once it has them all).
struct RouteContext {
    const ServerConfig& config;
    api::RenderService& service;
    api::JobStore* jobs;  // null with --jobs-max 0
    const api::JobStoreOptions& job_limits;
    api::Metrics& metrics;
    const std::atomic<bool>& draining;
    std::uint64_t assets_hash;
    std::string version;  // SYLVA_VERSION
    std::string assets;   // hex64(assets_hash)
};

// When the request of this thread arrived (set by admit()). cpp-httplib runs the
// pre-routing handler, the route handler and the logger of one request on the same thread.
Clock::time_point& request_start();

std::string hex64(std::uint64_t v);
void send_error(httplib::Response& res, const api::ApiError& e);
// Waits for a job submitted to the render queue. False (and the error answered, 503s with
// Retry-After) when the queue refused it — the refusal the queue gave — or it failed.
bool await_outcome(api::Submission& submitted, httplib::Response& res, api::RenderOutcome& out);
// Milliseconds between two instants, and a number of them as Server-Timing writes it.
double ms(Clock::time_point a, Clock::time_point b);
std::string fmt_ms(double v);

// The pre-routing handler: the request's bookkeeping and response headers, and what cannot
// wait for the body (a GET's token; a JSON body without a length or over --max-body).
// True when it answered.
bool admit(const RouteContext& ctx, const httplib::Request& req, httplib::Response& res);
// The bearer token of /v1/* (when one is set): false, and 401 answered, without it.
bool authorized(const RouteContext& ctx, const httplib::Request& req, httplib::Response& res);
// What refuses a JSON body's route once the body is read: the token, the media type, a
// worker not ready, a full queue (only for a route that takes a place in it). True when it
// answered.
bool refuse_post(const RouteContext& ctx, const httplib::Request& req, httplib::Response& res, bool queue);

// The handlers of the route table, by family.
using Request = httplib::Request;
using Response = httplib::Response;
void render_scene(const RouteContext&, const Request&, Response&);   // render_routes.cpp
void export_forest(const RouteContext&, const Request&, Response&);  // render_routes.cpp
void run_benchmark(const RouteContext&, const Request&, Response&);  // bench_routes.cpp
void submit_job(const RouteContext&, const Request&, Response&);     // job_routes.cpp
void get_job(const RouteContext&, const Request&, Response&);
void get_job_shard(const RouteContext&, const Request&, Response&);
void get_job_manifest(const RouteContext&, const Request&, Response&);
void delete_job(const RouteContext&, const Request&, Response&);
void estimate(const RouteContext&, const Request&, Response&);
void healthz(const RouteContext&, const Request&, Response&);  // service_routes.cpp
void readyz(const RouteContext&, const Request&, Response&);
void get_metrics(const RouteContext&, const Request&, Response&);
void get_openapi(const RouteContext&, const Request&, Response&);
void list_species(const RouteContext&, const Request&, Response&);
void playground_page(const RouteContext&, const Request&, Response&);
void playground_js(const RouteContext&, const Request&, Response&);
void playground_css(const RouteContext&, const Request&, Response&);

}  // namespace sylva::http
