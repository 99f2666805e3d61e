// The service's plain functions, and the route table of the HTTP server, tested without a server.
#include <cctype>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "routes.h"
#include "sylva/api/errors.h"
#include "sylva/api/etag.h"
#include "sylva/api/metrics.h"
#include "sylva/api/negotiate.h"
#include "sylva/api/openapi.h"
#include "sylva/api/util.h"
#include "sylva/scene/scene.h"

using namespace sylva;
using scene::OutputFormat;

namespace {
// The representations the tests name: a format of the table, or the JSON envelope.
struct Rep {
    static constexpr api::Representation Png{OutputFormat::Png}, Jpeg{OutputFormat::Jpeg}, Webp{OutputFormat::Webp}, Exr{OutputFormat::Exr},
        Gif{OutputFormat::Gif}, Tar{OutputFormat::Tar}, Json{OutputFormat::Png, true}, AnimatedJson{OutputFormat::Gif, true};
};
using Representation = Rep;
}  // namespace

TEST(Negotiate, ExplicitFormatWins) {
    EXPECT_EQ(api::negotiate(OutputFormat::Exr, "image/png"), Representation::Exr);
    EXPECT_EQ(api::negotiate(OutputFormat::Png, "application/json"), Representation::Png);
}

TEST(Negotiate, AcceptChooses) {
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, ""), Representation::Png);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "*/*"), Representation::Png);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "image/x-exr"), Representation::Exr);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "application/json"), Representation::Json);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "image/png;q=0.5, application/json"), Representation::Json);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "IMAGE/*"), Representation::Png);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "image/*;q=0.2, image/x-exr;q=0.9"), Representation::Exr);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "text/html, */*;q=0.1"), Representation::Png);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "image/jpeg"), Representation::Jpeg);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "image/webp, image/jpeg;q=0.5"), Representation::Webp);
    EXPECT_EQ(api::negotiate(OutputFormat::Jpeg, "image/png"), Representation::Jpeg);
    EXPECT_EQ(api::negotiate(OutputFormat::Webp, ""), Representation::Webp);
}

TEST(Negotiate, NothingAcceptable) {
    EXPECT_FALSE(api::negotiate(OutputFormat::Unset, "image/tiff"));
    EXPECT_FALSE(api::negotiate(OutputFormat::Unset, "image/png", true)) << "an animation cannot be a PNG";
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "*/*", true), Representation::Gif);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "application/json", true), Representation::AnimatedJson);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "application/x-tar", true), Representation::Tar);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "application/x-tar"), Representation::Tar);
    EXPECT_EQ(api::acceptable_types(false),
              "image/png, image/jpeg, image/webp, image/x-exr, application/json, image/gif, application/x-tar, model/gltf-binary");
    EXPECT_EQ(api::acceptable_types(true), "image/gif, application/json, application/x-tar, model/gltf-binary");
    EXPECT_FALSE(api::negotiate(OutputFormat::Unset, "image/png;q=0"));
    EXPECT_FALSE(api::negotiate(OutputFormat::Unset, "text/html, image/*;q=0"));
}

TEST(Negotiate, AScanAnswersItsOwnFormats) {
    EXPECT_EQ(api::acceptable_types(false, true), "application/vnd.las, application/x-ply, application/x-tar");
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "", false, true)->format, OutputFormat::Las);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "*/*", false, true)->format, OutputFormat::Las);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "application/x-ply", false, true)->format, OutputFormat::Ply);
    EXPECT_EQ(api::negotiate(OutputFormat::Unset, "application/x-tar", false, true)->format, OutputFormat::Tar);
    EXPECT_FALSE(api::negotiate(OutputFormat::Unset, "image/png", false, true)) << "a scan is no picture";
    EXPECT_FALSE(api::negotiate(OutputFormat::Unset, "application/vnd.las")) << "a picture is no scan";
}

TEST(Etag, DependsOnWhatDeterminesTheBytesOnly) {
    const auto a = api::make_etag("{}", Representation::Png, "llvmpipe", "0.1.0", 42);
    EXPECT_EQ(a, api::make_etag("{}", Representation::Png, "llvmpipe", "0.1.0", 42));
    EXPECT_EQ(a.front(), '"');
    EXPECT_EQ(a.back(), '"');
    EXPECT_NE(a, api::make_etag("{ }", Representation::Png, "llvmpipe", "0.1.0", 42));
    EXPECT_NE(a, api::make_etag("{}", Representation::Exr, "llvmpipe", "0.1.0", 42));
    EXPECT_NE(a, api::make_etag("{}", Representation::Json, "llvmpipe", "0.1.0", 42));
    EXPECT_NE(a, api::make_etag("{}", Representation::Png, "RTX", "0.1.0", 42));
    EXPECT_NE(a, api::make_etag("{}", Representation::Png, "llvmpipe", "0.1.1", 42));
    EXPECT_NE(a, api::make_etag("{}", Representation::Png, "llvmpipe", "0.1.0", 43));
    // No ambiguity between fields: "ab"+"c" differs from "a"+"bc".
    EXPECT_NE(api::make_etag("ab", Representation::Png, "c", "", 0), api::make_etag("a", Representation::Png, "bc", "", 0));
}

TEST(Etag, IfNoneMatch) {
    EXPECT_TRUE(api::if_none_match("\"abc\"", "\"abc\""));
    EXPECT_TRUE(api::if_none_match("\"x\", \"abc\"", "\"abc\""));
    EXPECT_TRUE(api::if_none_match("W/\"abc\"", "\"abc\""));
    EXPECT_TRUE(api::if_none_match("*", "\"abc\""));
    EXPECT_FALSE(api::if_none_match("", "\"abc\""));
    EXPECT_FALSE(api::if_none_match("\"abcd\"", "\"abc\""));
}

TEST(Util, Base64) {
    EXPECT_EQ(api::base64_encode(""), "");
    EXPECT_EQ(api::base64_encode("f"), "Zg==");
    EXPECT_EQ(api::base64_encode("fo"), "Zm8=");
    EXPECT_EQ(api::base64_encode("foo"), "Zm9v");
    EXPECT_EQ(api::base64_encode("foobar"), "Zm9vYmFy");
    EXPECT_EQ(api::base64_encode(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(Util, RequestIds) {
    EXPECT_EQ(api::request_id("abc-1.2_3"), "abc-1.2_3");
    EXPECT_EQ(api::request_id("a b").size(), 16u);
    EXPECT_EQ(api::request_id("").size(), 16u);
    EXPECT_EQ(api::request_id(std::string(65, 'a')).size(), 16u);
    EXPECT_EQ(api::request_id("x\r\nSet-Cookie: a").size(), 16u);
    EXPECT_NE(api::request_id(""), api::request_id(""));
}

TEST(Util, TokensCompareInFullAndParse) {
    EXPECT_TRUE(api::constant_time_equal("secret", "secret"));
    EXPECT_FALSE(api::constant_time_equal("secret", "secreT"));
    EXPECT_FALSE(api::constant_time_equal("secret", "secret2"));
    EXPECT_FALSE(api::constant_time_equal("", "x"));
    EXPECT_EQ(api::bearer_token("Bearer abc"), "abc");
    EXPECT_EQ(api::bearer_token("Basic abc"), "");
    EXPECT_EQ(api::bearer_token("Bearer"), "");
}

TEST(Errors, JsonShape) {
    const auto j = nlohmann::json::parse(api::error_body({422, "invalid_scene", "must be in [16, 4096]", "/image/width"}));
    EXPECT_EQ(j["error"]["code"], "invalid_scene");
    EXPECT_EQ(j["error"]["field"], "/image/width");
    const auto k = nlohmann::json::parse(api::error_body({503, "queue_full", "full", ""}));
    EXPECT_TRUE(k["error"]["field"].is_null());
}

TEST(Metrics, PrometheusText) {
    api::Metrics m;
    m.request("POST /v1/render", 200, 0.2);
    m.request("POST /v1/render", 200, 3.0);
    m.request("POST /v1/render", 422, 0.001);
    m.frame(0.1);
    m.set_device("llvm\"pipe", "mesa", "cpu");
    const std::string t = m.prometheus({2, 3, true, {}});
    EXPECT_NE(t.find("sylva_http_requests_total{route=\"POST /v1/render\",status=\"200\"} 2\n"), std::string::npos);
    EXPECT_NE(t.find("sylva_http_request_duration_seconds_bucket{route=\"POST /v1/render\",le=\"0.25\"} 2\n"), std::string::npos);
    EXPECT_NE(t.find("sylva_http_request_duration_seconds_bucket{route=\"POST /v1/render\",le=\"+Inf\"} 3\n"), std::string::npos);
    EXPECT_NE(t.find("sylva_frame_seconds_count 1\n"), std::string::npos);
    EXPECT_NE(t.find("sylva_render_queue_depth 2\n"), std::string::npos);
    EXPECT_NE(t.find("sylva_renders_in_flight 3\n"), std::string::npos);
    EXPECT_NE(t.find("device=\"llvm\\\"pipe\""), std::string::npos) << "label values are escaped";
    scene::ForestCacheStats tc;
    tc.bytes = 1234;
    tc.entries = 2;
    tc.capacity_bytes = 268435456;
    tc.hits = 7;
    tc.misses = 3;
    tc.shared = 1;
    tc.evictions = 4;
    tc.too_large = 5;
    const std::string c = m.prometheus({0, 0, true, tc});
    for (const char* line : {"sylva_tree_cache_bytes 1234\n", "sylva_tree_cache_entries 2\n", "sylva_tree_cache_capacity_bytes 268435456\n",
                             "sylva_tree_cache_hits_total 7\n", "sylva_tree_cache_misses_total 3\n", "sylva_tree_cache_shared_total 1\n",
                             "sylva_tree_cache_evictions_total 4\n", "sylva_tree_cache_too_large_total 5\n",
                             "# TYPE sylva_tree_cache_hits_total counter\n", "# TYPE sylva_tree_cache_bytes gauge\n"})
        EXPECT_NE(c.find(line), std::string::npos) << line;
}

// The metric labels come from the route table (server/http/routes.cpp): a known route by its
// template, with the request's method; anything else "other".
TEST(Routes, LabelsAreTheTablesTemplates) {
    EXPECT_EQ(http::route_label("GET", "/x/../../etc"), "other");
    EXPECT_EQ(http::route_label("POST", "/v1/render"), "POST /v1/render");
    EXPECT_EQ(http::route_label("PUT", "/v1/render"), "PUT /v1/render") << "the request's method, not the route's";
    EXPECT_EQ(http::route_label("HEAD", "/healthz"), "HEAD /healthz");
    EXPECT_EQ(http::route_label("GET", "/"), "GET /");
    EXPECT_EQ(http::route_label("GET", "/v1/jobs/abc123"), "GET /v1/jobs/{id}") << "ids are not labels";
    EXPECT_EQ(http::route_label("DELETE", "/v1/jobs/ABC"), "DELETE /v1/jobs/{id}");
    EXPECT_EQ(http::route_label("GET", "/v1/jobs/abc/shards/7"), "GET /v1/jobs/{id}/shards/{shard}");
    EXPECT_EQ(http::route_label("GET", "/v1/jobs/abc/manifest"), "GET /v1/jobs/{id}/manifest");
    EXPECT_EQ(http::route_label("GET", "/v1/jobs/abc/other"), "other");
    EXPECT_EQ(http::route_label("GET", "/v1/renderx"), "other");
    EXPECT_EQ(http::route_label("GET", "/playground.js"), "other") << "the page's files are not counted apart";
    for (const http::Route& r : http::routes()) {
        if (!r.label) continue;
        EXPECT_EQ(http::route_label(r.method, r.label), std::string(r.method) + " " + r.label) << r.label;
    }
}

TEST(Routes, FindRouteMatchesMethodAndWholePath) {
    const http::Route* render = http::find_route("POST", "/v1/render");
    ASSERT_NE(render, nullptr);
    EXPECT_TRUE(render->json_body);
    EXPECT_TRUE(render->queued);
    EXPECT_EQ(http::find_route("GET", "/v1/render"), nullptr);
    EXPECT_EQ(http::find_route("POST", "/v1/render/x"), nullptr);
    const http::Route* job = http::find_route("POST", "/v1/jobs");
    ASSERT_NE(job, nullptr);
    EXPECT_TRUE(job->json_body);
    EXPECT_FALSE(job->queued) << "a batch job does not take a place in the render queue";
    ASSERT_NE(http::find_route("DELETE", "/v1/jobs/abc1"), nullptr);
    EXPECT_STREQ(http::find_route("DELETE", "/v1/jobs/abc1")->openapi, "/v1/jobs/{id}");
    EXPECT_EQ(http::find_route("GET", "/v1/jobs/ABC"), nullptr);
}

// Every route of the table that has an OpenAPI path has its operation in the document
// openapi.cpp writes, and the document describes no operation the table has not: a route
// added to the table without its operation (or an operation without its route) fails here.
TEST(Routes, TableAndOpenApiNameTheSameOperations) {
    std::set<std::pair<std::string, std::string>> table, described, served;
    for (const http::Route& r : http::routes()) {
        if (!r.openapi) continue;
        std::string method = r.method;
        for (auto& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        table.emplace(method, r.openapi);
    }
    const auto operations = [](const nlohmann::json& doc, std::set<std::pair<std::string, std::string>>& into) {
        for (const auto& [path, item] : doc.at("paths").items())
            for (const auto& [method, op] : item.items()) into.emplace(method, path);
    };
    const nlohmann::json doc = http::described_operations("0.1.0");
    operations(doc, described);
    operations(http::openapi_document("0.1.0"), served);
    EXPECT_EQ(table, described);
    EXPECT_EQ(served, described);
    EXPECT_TRUE(http::openapi_document("0.1.0") == doc) << "/openapi.json is the document openapi.cpp writes";
}

TEST(OpenApi, EmbedsTheSceneSchemaAndGivesItBack) {
    const auto doc = api::openapi_document(scene::scene_schema(), "0.1.0");
    const auto& s = doc["components"]["schemas"]["Scene"];
    EXPECT_EQ(s["properties"]["camera"]["$ref"], "#/components/schemas/Scene/$defs/camera");
    EXPECT_EQ(s["properties"]["cameras"]["items"]["$ref"], "#/components/schemas/Scene/$defs/camera");
    EXPECT_EQ(s["$defs"]["camera"]["properties"]["position"]["$ref"], "#/components/schemas/Scene/$defs/vec3");
    const auto back = api::scene_schema_from_openapi(doc);
    EXPECT_EQ(back["$defs"]["camera"]["properties"]["position"]["$ref"], "#/$defs/vec3");
    auto original = scene::scene_schema().raw();
    original.erase("$schema");
    original.erase("$id");
    EXPECT_EQ(back, original) << "the published schema is the schema file";
}
