// The route table (see routes.h) and what is derived from it: registration on cpp-httplib,
// the route a request goes to, its metric label, and the paths of the OpenAPI document.
#include "routes.h"

#include <cctype>
#include <regex>
#include <stdexcept>
#include <vector>

#include <httplib.h>

#include "route_support.h"
#include "sylva/api/openapi.h"
#include "sylva/batch/job.h"
#include "sylva/bench/benchmark.h"
#include "sylva/bench/still.h"
#include "sylva/scene/scene.h"

namespace sylva::http {

namespace {

// A new route: one line here, its handler in its family's file (route_support.h declares
// it), its operation in server/api/src/openapi.cpp (the unit test
// Routes.TableAndOpenApiNameTheSameOperations fails without it).
constexpr bool kBody = true, kQueued = true, kMetricsPort = true, no = false;
constexpr Route kRoutes[] = {
    // method, pattern, OpenAPI path, metric label, JSON body, queued, metrics port, handler
    {"POST", "/v1/render", "/v1/render", "/v1/render", kBody, kQueued, no, render_scene},
    {"POST", "/v1/export", "/v1/export", "/v1/export", kBody, kQueued, no, export_forest},
    {"POST", "/v1/benchmark", "/v1/benchmark", "/v1/benchmark", kBody, kQueued, no, run_benchmark},
    {"POST", "/v1/jobs", "/v1/jobs", "/v1/jobs", kBody, no, no, submit_job},
    {"GET", R"(/v1/jobs/([a-z0-9]+))", "/v1/jobs/{id}", "/v1/jobs/{id}", no, no, no, get_job},
    {"GET", R"(/v1/jobs/([a-z0-9]+)/shards/([0-9]{1,9}))", "/v1/jobs/{id}/shards/{shard}", "/v1/jobs/{id}/shards/{shard}", no, no, no,
     get_job_shard},
    {"GET", R"(/v1/jobs/([a-z0-9]+)/manifest)", "/v1/jobs/{id}/manifest", "/v1/jobs/{id}/manifest", no, no, no, get_job_manifest},
    {"DELETE", R"(/v1/jobs/([a-z0-9]+))", "/v1/jobs/{id}", "/v1/jobs/{id}", no, no, no, delete_job},
    {"POST", "/v1/estimate", "/v1/estimate", "/v1/estimate", kBody, no, no, estimate},
    {"GET", "/v1/species", "/v1/species", "/v1/species", no, no, no, list_species},
    {"GET", "/healthz", "/healthz", "/healthz", no, no, no, healthz},
    {"GET", "/readyz", "/readyz", "/readyz", no, no, no, readyz},
    {"GET", "/metrics", "/metrics", "/metrics", no, no, kMetricsPort, get_metrics},
    {"GET", "/openapi.json", "/openapi.json", "/openapi.json", no, no, no, get_openapi},
    // The playground page and its two files: open without a token (only /v1/* needs one).
    {"GET", "/", "/", "/", no, no, no, playground_page},
    {"GET", "/playground.js", nullptr, nullptr, no, no, no, playground_js},
    {"GET", "/playground.css", nullptr, nullptr, no, no, no, playground_css},
};

// A path against a label's template: the characters alike, {name} a run without '/'.
bool matches_template(std::string_view path, std::string_view tmpl) {
    std::size_t p = 0;
    for (std::size_t i = 0; i < tmpl.size(); ++i) {
        if (tmpl[i] == '{') {
            i = tmpl.find('}', i);
            while (p < path.size() && path[p] != '/') ++p;
        } else if (p >= path.size() || path[p++] != tmpl[i]) {
            return false;
        }
    }
    return p == path.size();
}

std::string lowercase(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

std::span<const Route> routes() { return kRoutes; }

const Route* find_route(std::string_view method, const std::string& path) {
    static const std::vector<std::regex> patterns = [] {
        std::vector<std::regex> v;
        for (const Route& r : kRoutes) v.emplace_back(r.pattern);
        return v;
    }();
    for (std::size_t i = 0; i < std::size(kRoutes); ++i)
        if (method == kRoutes[i].method && std::regex_match(path, patterns[i])) return &kRoutes[i];
    return nullptr;
}

std::string route_label(const std::string& method, const std::string& path) {
    for (const Route& r : kRoutes)
        if (r.label && matches_template(path, r.label)) return method + " " + r.label;
    return "other";
}

void register_routes(httplib::Server& server, httplib::Server* metrics_server, const RouteContext& ctx) {
    for (const Route& r : kRoutes) {
        httplib::Server& s = r.metrics_port && metrics_server ? *metrics_server : server;
        httplib::Server::Handler handler = [&r, &ctx](const Request& req, Response& res) {
            if (r.json_body && refuse_post(ctx, req, res, r.queued)) return;
            r.handler(ctx, req, res);
        };
        const std::string_view method = r.method;
        if (method == "GET") s.Get(r.pattern, std::move(handler));
        else if (method == "POST") s.Post(r.pattern, std::move(handler));
        else if (method == "DELETE") s.Delete(r.pattern, std::move(handler));
        else throw std::logic_error(std::string("route table: no registration for method ") + r.method);
    }
}

nlohmann::json described_operations(std::string_view version) {
    return api::openapi_document(scene::scene_schema(), version, nlohmann::json::parse(bench::request_schema_text()),
                                 nlohmann::json::parse(bench::report_schema_text()),
                                 nlohmann::json::parse(bench::still_report_schema_text()), nlohmann::json::parse(batch::job_schema_text()));
}

nlohmann::json openapi_document(std::string_view version) {
    nlohmann::json doc = described_operations(version);
    const nlohmann::json described = std::move(doc["paths"]);
    doc["paths"] = nlohmann::json::object();
    for (const Route& r : kRoutes) {
        if (!r.openapi) continue;
        const std::string op = lowercase(r.method);
        const auto path = described.find(r.openapi);
        if (path != described.end() && path->contains(op)) doc["paths"][r.openapi][op] = (*path)[op];
    }
    return doc;
}

}  // namespace sylva::http
