// The service's own routes: /healthz, /readyz, /metrics, /openapi.json, /v1/species, and the
// playground page with its two static files (embedded at build time, served with a strong ETag).
#include <httplib.h>

#include "route_support.h"
#include "routes.h"
#include "sylva/api/etag.h"
#include "sylva/api/species.h"

// The playground page (server/http/playground/), embedded at build time.
extern const unsigned char kPlaygroundHtml[];
extern const unsigned char kPlaygroundJs[];
extern const unsigned char kPlaygroundCss[];

namespace sylva::http {

namespace {

// A static file of the page: served with no-cache and a strong ETag of its bytes.
struct StaticFile {
    std::string body;
    std::string type;
    std::string etag;
};

StaticFile static_file(const unsigned char* text, const char* type) {
    std::string body(reinterpret_cast<const char*>(text));
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a
    for (const unsigned char c : body) h = (h ^ c) * 1099511628211ull;
    std::string etag = "\"";  // built by appends: GCC 12's -Wrestrict misfires on operator+ here
    etag += hex64(h);
    etag += '"';
    return {std::move(body), type, std::move(etag)};
}

void serve_static(const StaticFile& f, const Request& req, Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_header("ETag", f.etag);
    if (api::if_none_match(req.get_header_value("If-None-Match"), f.etag)) {
        res.status = 304;
        return;
    }
    res.set_content(f.body, f.type);
}

}  // namespace

void healthz(const RouteContext&, const Request&, Response& res) { res.set_content("ok\n", "text/plain"); }

void readyz(const RouteContext& ctx, const Request&, Response& res) {
    if (ctx.service.ready() && !ctx.draining) {
        res.set_content("ready\n", "text/plain");
    } else {
        std::string why = ctx.draining ? "draining" : !ctx.service.start_error().empty() ? ctx.service.start_error() : "starting";
        send_error(res, {503, "not_ready", why, ""});
    }
}

void get_metrics(const RouteContext& ctx, const Request&, Response& res) {
    res.set_content(ctx.metrics.prometheus({ctx.service.queue_depth(), ctx.service.in_flight(), ctx.service.ready() && !ctx.draining,
                                            ctx.service.tree_cache_stats()}),
                    "text/plain; version=0.0.4");
}

void get_openapi(const RouteContext& ctx, const Request&, Response& res) {
    static const std::string doc = openapi_document(ctx.version).dump(1);
    res.set_content(doc, "application/json");
}

void list_species(const RouteContext& ctx, const Request&, Response& res) {
    res.set_content(nlohmann::json{{"species", api::species_catalogue(ctx.service.species())}}.dump(), "application/json");
}

void playground_page(const RouteContext&, const Request& req, Response& res) {
    static const StaticFile f = static_file(kPlaygroundHtml, "text/html; charset=utf-8");
    serve_static(f, req, res);
}

void playground_js(const RouteContext&, const Request& req, Response& res) {
    static const StaticFile f = static_file(kPlaygroundJs, "text/javascript; charset=utf-8");
    serve_static(f, req, res);
}

void playground_css(const RouteContext&, const Request& req, Response& res) {
    static const StaticFile f = static_file(kPlaygroundCss, "text/css; charset=utf-8");
    serve_static(f, req, res);
}

}  // namespace sylva::http
