#pragma once
// `sylva serve`: the HTTP service. `sylva health`: the container's health probe.
#include <memory>
#include <string>
#include <thread>

#include "assets.h"
#include "http_server.h"

namespace sylva::app {

// Fills unset fields from SYLVA_HOST, SYLVA_PORT, SYLVA_METRICS_PORT, SYLVA_WORKERS,
// SYLVA_QUEUE, SYLVA_MAX_BODY, SYLVA_REQUEST_TIMEOUT, SYLVA_API_TOKEN, SYLVA_DEVICE.
// Flags given on the command line win over the environment. Throws std::invalid_argument
// for values that are not numbers in range.
void apply_environment(http::ServerConfig& config, const std::vector<std::string>& flags_given);
// Serves until SIGTERM or SIGINT; then stops accepting, finishes in-flight renders and
// returns 0.
int cmd_serve(const Assets& assets, const http::ServerConfig& config);

// This build's service on an ephemeral local port, serving on its own thread from
// construction (ready: its render worker started) to destruction (stopped, in-flight
// requests answered); for the benchmarks that measure it over HTTP. Throws
// std::runtime_error when the worker does not start.
class LocalService {
public:
    LocalService(const Assets& assets, http::ServerConfig config);
    ~LocalService();
    LocalService(const LocalService&) = delete;
    LocalService& operator=(const LocalService&) = delete;
    int port() const { return port_; }
    http::HttpServer& server() { return *server_; }

private:
    std::unique_ptr<http::HttpServer> server_;
    std::thread listener_;
    int port_ = 0;
};

// GET http://HOST:PORT/healthz; 0 when it answers 200.
int cmd_health(const std::string& host, int port);

}  // namespace sylva::app
