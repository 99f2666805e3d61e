// The service end to end: renders, representations, ETags, metrics, probes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "server_support.h"
#include "sylva/api/util.h"
#include "sylva/bench/still.h"
#include "sylva/scene/json_schema.h"

using namespace sylva;

namespace {

struct Decoded {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> names;
    std::vector<float> pixels;
};

Decoded decode(const std::string& bytes, const char* name) {
    Decoded d;
    OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open(name, nullptr, &mem);
    if (!in) return d;
    d.width = in->spec().width;
    d.height = in->spec().height;
    d.channels = in->spec().nchannels;
    d.names = in->spec().channelnames;
    d.pixels.resize(std::size_t(d.width) * d.height * d.channels);
    in->read_image(0, 0, 0, d.channels, OIIO::TypeDesc::FLOAT, d.pixels.data());
    return d;
}

const char* kScene = R"({"seed": 3, "forest": {"trees": 15}, "image": {"width": 320, "height": 200}})";

}  // namespace

TEST(Http, RenderAnswersAPngOfTheRequestedSizeShowingTrees) {
    auto c = test::shared_server().client();
    auto res = test::post_scene(c, kScene);
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
    const auto img = decode(res->body, "frame.png");
    ASSERT_EQ(img.width, 320);
    ASSERT_EQ(img.height, 200);
    ASSERT_EQ(img.channels, 3) << "an opaque frame is written as RGB";
    const std::size_t nc = std::size_t(img.channels);
    // Not a flat frame: many distinct colours.
    std::set<std::uint32_t> colours;
    for (std::size_t i = 0; i < img.pixels.size(); i += nc)
        colours.insert((std::uint32_t(img.pixels[i] * 255) << 16) | (std::uint32_t(img.pixels[i + 1] * 255) << 8) |
                       std::uint32_t(img.pixels[i + 2] * 255));
    EXPECT_GT(colours.size(), 500u);
    // Trees: the same request as EXR says which pixels show a tree (its id channel) and
    // which the sky (no id, no depth). They cover a real part of the frame, and in the PNG
    // they are darker than the sky they stand against.
    auto exr = test::post_scene(c, kScene, {{"Accept", "image/x-exr"}});
    ASSERT_TRUE(exr);
    ASSERT_EQ(exr->status, 200) << exr->body;
    const auto ids = decode(exr->body, "frame.exr");
    ASSERT_EQ(ids.width, img.width);
    ASSERT_EQ(ids.height, img.height);
    const auto channel = [&](const char* name) { return int(std::find(ids.names.begin(), ids.names.end(), name) - ids.names.begin()); };
    const int id = channel("id"), z = channel("Z");
    ASSERT_LT(id, ids.channels);
    ASSERT_LT(z, ids.channels);
    double tree_light = 0.0, sky_light = 0.0;
    std::size_t tree_px = 0, sky_px = 0;
    for (std::size_t p = 0; p < std::size_t(img.width) * std::size_t(img.height); ++p) {
        const float* px = &img.pixels[nc * p];
        const double light = (px[0] + px[1] + px[2]) / 3.0;
        if (ids.pixels[std::size_t(ids.channels) * p + std::size_t(id)] != 0.0f) {
            tree_light += light;
            ++tree_px;
        } else if (std::isinf(ids.pixels[std::size_t(ids.channels) * p + std::size_t(z)])) {
            sky_light += light;
            ++sky_px;
        }
    }
    const std::size_t frame_px = std::size_t(img.width) * std::size_t(img.height);
    std::printf("trees on %.1f %% of the frame, sky on %.1f %%; mean light %.3f on the trees, %.3f in the sky\n",
                100.0 * double(tree_px) / double(frame_px), 100.0 * double(sky_px) / double(frame_px),
                tree_px ? tree_light / double(tree_px) : 0.0, sky_px ? sky_light / double(sky_px) : 0.0);
    ASSERT_GT(tree_px, frame_px / 50) << "trees on under 2 % of the frame";
    ASSERT_GT(sky_px, frame_px / 50);
    EXPECT_LT(tree_light / double(tree_px), 0.8 * sky_light / double(sky_px)) << "tree pixels are darker than the sky";
    // Headers: timing, frame time, version, assets, ETag, Vary.
    EXPECT_NE(res->get_header_value("Server-Timing").find("render;dur="), std::string::npos);
    for (const char* phase : {"parse", "grow", "pose", "render", "readback", "encode"})
        EXPECT_NE(res->get_header_value("Server-Timing").find(std::string(phase) + ";dur="), std::string::npos) << phase;
    EXPECT_GT(std::stod(res->get_header_value("X-Sylva-Frame-Ms")), 0.0);
    EXPECT_GT(std::stod(res->get_header_value("X-Sylva-FPS")), 0.0);
    EXPECT_EQ(res->get_header_value("X-Sylva-Version"), SYLVA_VERSION);
    EXPECT_EQ(res->get_header_value("X-Sylva-Assets").size(), 16u);
    EXPECT_EQ(res->get_header_value("Vary"), "Accept");
    EXPECT_EQ(res->get_header_value("ETag").front(), '"');
}

TEST(Http, ExrByFormatOrByAccept) {
    auto c = test::shared_server().client();
    auto by_field = test::post_scene(c, R"({"forest": {"trees": 10}, "image": {"width": 128, "height": 96}, "output": {"format": "exr"}})");
    ASSERT_TRUE(by_field);
    ASSERT_EQ(by_field->status, 200) << by_field->body;
    EXPECT_EQ(by_field->get_header_value("Content-Type"), "image/x-exr");
    const auto img = decode(by_field->body, "frame.exr");
    EXPECT_EQ(img.width, 128);
    EXPECT_EQ(img.channels, 6);
    EXPECT_NE(std::find(img.names.begin(), img.names.end(), "id"), img.names.end());
    EXPECT_NE(std::find(img.names.begin(), img.names.end(), "Z"), img.names.end());
    auto by_accept =
        test::post_scene(c, R"({"forest": {"trees": 10}, "image": {"width": 128, "height": 96}})", {{"Accept", "image/x-exr"}});
    ASSERT_EQ(by_accept->status, 200);
    EXPECT_EQ(by_accept->get_header_value("Content-Type"), "image/x-exr");
    EXPECT_EQ(by_accept->body, by_field->body);
}

TEST(Http, JsonRepresentationCarriesMetricsAndTheImage) {
    auto c = test::shared_server().client();
    auto res = test::post_scene(c, kScene, {{"Accept", "application/json"}});
    ASSERT_EQ(res->status, 200) << res->body;
    const auto j = nlohmann::json::parse(res->body);
    EXPECT_EQ(j["metrics"]["trees"], 15);
    EXPECT_GT(j["metrics"]["triangles"].get<long>(), 1000);
    EXPECT_GT(j["metrics"]["fps"].get<double>(), 0.0);
    EXPECT_FALSE(j["metrics"]["device"].get<std::string>().empty());
    auto png = test::post_scene(c, kScene);
    EXPECT_EQ(j["image"]["base64"], api::base64_encode(png->body));
    // The stand as planted: its density and, per species of the mix, count and heights.
    const auto& stand = j["stand"];
    EXPECT_GT(stand["area_ha"].get<double>(), 0.0);
    EXPECT_NEAR(stand["stems_per_ha"].get<double>(), 15.0 / stand["area_ha"].get<double>(), 1e-3);
    int trees = 0;
    for (const auto& s : stand["species"]) {
        trees += s["trees"].get<int>();
        if (s["trees"].get<int>() > 0) {
            EXPECT_LE(s["height_m"][0].get<double>(), s["height_m"][1].get<double>()) << s;
        }
        EXPECT_LE(s["suppressed"].get<int>(), s["trees"].get<int>());
    }
    EXPECT_EQ(trees, 15);
    EXPECT_EQ(stand["species"].size(), 5u);  // the default mix
    // Its leaf area: the species' shares add up to it; the LAI is it over the ground.
    double leaf = 0.0;
    for (const auto& s : stand["species"]) leaf += s["leaf_area_m2"].get<double>();
    EXPECT_GT(stand["leaf_area_m2"].get<double>(), 100.0);
    EXPECT_NEAR(leaf, stand["leaf_area_m2"].get<double>(), 1e-6 * leaf);
    EXPECT_NEAR(stand["leaf_area_index"].get<double>(), stand["leaf_area_m2"].get<double>() / (stand["area_ha"].get<double>() * 1e4),
                1e-3 * stand["leaf_area_index"].get<double>());
}

TEST(Http, EtagIsStableAndIfNoneMatchGives304) {
    auto c = test::shared_server().client();
    auto a = test::post_scene(c, kScene);
    auto b = test::post_scene(c, kScene);
    ASSERT_EQ(a->status, 200);
    EXPECT_EQ(a->get_header_value("ETag"), b->get_header_value("ETag"));
    EXPECT_EQ(a->body, b->body) << "same request, same device: same bytes";
    auto exr = test::post_scene(c, kScene, {{"Accept", "image/x-exr"}});
    EXPECT_NE(exr->get_header_value("ETag"), a->get_header_value("ETag")) << "one ETag per representation";
    auto other = test::post_scene(c, R"({"seed": 4, "forest": {"trees": 15}, "image": {"width": 320, "height": 200}})");
    EXPECT_NE(other->get_header_value("ETag"), a->get_header_value("ETag"));
    auto cached = test::post_scene(c, kScene, {{"If-None-Match", a->get_header_value("ETag")}});
    EXPECT_EQ(cached->status, 304);
    EXPECT_TRUE(cached->body.empty());
    EXPECT_EQ(cached->get_header_value("ETag"), a->get_header_value("ETag"));
    auto stale = test::post_scene(c, kScene, {{"If-None-Match", "\"0000\""}});
    EXPECT_EQ(stale->status, 200);
}

TEST(Http, ProbesAndIndex) {
    auto c = test::shared_server().client();
    EXPECT_EQ(c.Get("/healthz")->status, 200);
    EXPECT_EQ(c.Get("/readyz")->status, 200);
    auto index = c.Get("/");
    EXPECT_EQ(index->status, 200);
    EXPECT_NE(index->body.find("/v1/render"), std::string::npos);
}

// GET /v1/species: every species of the asset set with its names, reference sizes and the
// heights and ages a scene draws by default (the playground's species list).
TEST(Http, SpeciesListsEverySpeciesWithItsNamesAndReferenceSizes) {
    auto c = test::shared_server().client();
    auto r = c.Get("/v1/species");
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    const auto doc = nlohmann::json::parse(r->body);
    const auto& all = test::assets().species.species();
    ASSERT_EQ(doc["species"].size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
        const auto& e = doc["species"][i];
        SCOPED_TRACE(all[i].name);
        EXPECT_EQ(e["name"], all[i].name);
        EXPECT_EQ(e["common_name"], all[i].common_name);
        EXPECT_EQ(e["latin"], all[i].latin);
        EXPECT_FALSE(e["latin"].get<std::string>().empty());
        EXPECT_EQ(e["reference"]["height_m"][0].get<float>(), all[i].reference.height_m.min);
        EXPECT_EQ(e["reference"]["height_m"][1].get<float>(), all[i].reference.height_m.max);
        // The default heights lie in the reference range, and the ages grow them.
        const float lo = e["default_height_m"][0], hi = e["default_height_m"][1];
        EXPECT_LE(all[i].reference.height_m.min, lo);
        EXPECT_LT(lo, hi);
        EXPECT_LE(hi, all[i].reference.height_m.max);
        ASSERT_TRUE(e["default_age_years"][0].is_number());
        ASSERT_TRUE(e["default_age_years"][1].is_number());
        EXPECT_NEAR(all[i].growth.height_at(e["default_age_years"][0].get<float>()), lo, 0.05f * lo);
        EXPECT_LT(e["default_age_years"][0].get<double>(), e["default_age_years"][1].get<double>());
    }
}

// Server-Timing's phases add up to its total (the request's arrival to the answer ready),
// for one picture and for an animation, whose other views' drawing is `other`; X-Sylva-Stand
// is the stand as planted.
TEST(Http, ServerTimingPhasesAddUpToTheTotalAndTheStandComesAlong) {
    auto c = test::shared_server().client();
    for (const char* scene : {kScene, R"({"forest": {"trees": 4}, "image": {"width": 96, "height": 64}, "output": {"frames": 3}})"}) {
        SCOPED_TRACE(scene);
        auto r = test::post_scene(c, scene);
        ASSERT_EQ(r->status, 200) << r->body;
        const std::string timing = r->get_header_value("Server-Timing");
        const std::regex entry(R"(([a-z]+);dur=([0-9.]+))");
        double sum = 0.0, total = -1.0;
        std::vector<std::string> names;
        for (auto it = std::sregex_iterator(timing.begin(), timing.end(), entry); it != std::sregex_iterator(); ++it) {
            const double dur = std::stod((*it)[2]);
            names.push_back((*it)[1]);
            if (names.back() == "total") total = dur;
            else sum += dur;
        }
        const std::vector<std::string> want = {"parse",  "plan",     "queue", "grow",   "pose", "upload",
                                               "render", "readback", "other", "encode", "total"};
        EXPECT_EQ(names, want) << timing;
        ASSERT_GT(total, 0.0) << timing;
        EXPECT_NEAR(sum, total, 0.5 + 0.01 * total) << timing;  // rounding and the hand-offs between threads
        // The stand as planted comes with every picture: its species' trees are the forest's.
        const auto stand = nlohmann::json::parse(r->get_header_value("X-Sylva-Stand"));
        const auto scene_json = nlohmann::json::parse(scene);
        int trees = 0;
        for (const auto& share : stand["species"]) trees += share["trees"].get<int>();
        EXPECT_EQ(trees, scene_json["forest"]["trees"].get<int>());
        EXPECT_GT(stand["stems_per_ha"].get<double>(), 0.0);
    }
}

TEST(Http, MetricsParseAsPrometheusAndCountersMove) {
    auto c = test::shared_server().client();
    auto scrape = [&] {
        auto m = c.Get("/metrics");
        EXPECT_EQ(m->status, 200);
        return m->body;
    };
    const std::regex sample(
        R"(^[a-zA-Z_:][a-zA-Z0-9_:]*(\{([a-zA-Z_][a-zA-Z0-9_]*="([^"\\]|\\.)*",?)*\})? -?([0-9.]+([eE][-+]?[0-9]+)?|\+Inf|NaN)$)");
    auto counter = [](const std::string& text, const std::string& series) {
        const auto p = text.find(series + " ");
        return p == std::string::npos ? 0.0 : std::stod(text.substr(p + series.size() + 1));
    };
    const std::string before = scrape();
    const auto rendered = test::post_scene(c, kScene);
    ASSERT_TRUE(rendered);
    ASSERT_EQ(rendered->status, 200) << rendered->body;
    // cpp-httplib runs the logger, which counts the request, after it has written the
    // response: a scrape right after the response may come first. Scrape until it is
    // counted (at most 5 s).
    const std::string series = "sylva_http_requests_total{route=\"POST /v1/render\",status=\"200\"}";
    std::string after = scrape();
    for (int i = 0; i < 50 && counter(after, series) < counter(before, series) + 1; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        after = scrape();
    }
    std::istringstream lines(after);
    std::string line;
    int samples = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#') {
            if (!line.empty()) {
                EXPECT_TRUE(line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) << line;
            }
            continue;
        }
        EXPECT_TRUE(std::regex_match(line, sample)) << line;
        ++samples;
    }
    EXPECT_GT(samples, 20);
    // At least this request (an earlier test's abandoned request may finish meanwhile).
    EXPECT_GE(counter(after, series), counter(before, series) + 1);
    EXPECT_GT(counter(after, "sylva_frame_seconds_count"), counter(before, "sylva_frame_seconds_count"));
    for (const char* g : {"sylva_render_queue_depth", "sylva_renders_in_flight", "sylva_ready", "sylva_device_info{"})
        EXPECT_NE(after.find(g), std::string::npos) << g;
}

// The tree cache across requests: the same forest from another camera is a hit (in the
// JSON metrics, Server-Timing and /metrics), and the bytes of a request answered from the
// cache are the bytes of the same request grown cold, and of a server without a cache.
namespace {
double sample_of(const std::string& text, const std::string& series) {
    const auto p = text.find("\n" + series + " ");
    return p == std::string::npos ? -1.0 : std::stod(text.substr(p + series.size() + 2));
}

const char* kCachedScene = R"({"seed": 91, "forest": {"trees": 8}, "image": {"width": 160, "height": 100}, "output": {"format": "png"}})";
}  // namespace

TEST(Http, TheSameForestFromAnotherCameraIsATreeCacheHit) {
    auto c = test::shared_server().client();
    const std::string before = c.Get("/metrics")->body;
    auto cold = test::post_scene(c, kCachedScene);
    ASSERT_TRUE(cold);
    ASSERT_EQ(cold->status, 200) << cold->body;
    EXPECT_NE(cold->get_header_value("Server-Timing").find("grow;dur="), std::string::npos);
    EXPECT_NE(cold->get_header_value("Server-Timing").find("desc=\"cache miss\""), std::string::npos)
        << cold->get_header_value("Server-Timing");
    auto warm = test::post_scene(c, kCachedScene);
    ASSERT_TRUE(warm);
    ASSERT_EQ(warm->status, 200) << warm->body;
    EXPECT_NE(warm->get_header_value("Server-Timing").find("desc=\"cache hit\""), std::string::npos)
        << warm->get_header_value("Server-Timing");
    EXPECT_EQ(warm->body, cold->body) << "a forest from the cache renders the bytes of one grown for the request";
    auto moved =
        test::post_scene(c, R"({"seed": 91, "forest": {"trees": 8}, "camera": {"position": [-25, 9, -25], "target": [0, 4, 0]}, "time": 1.5,
              "image": {"width": 200, "height": 120}})",
                         {{"Accept", "application/json"}});
    ASSERT_TRUE(moved);
    ASSERT_EQ(moved->status, 200) << moved->body;
    const auto j = nlohmann::json::parse(moved->body);
    EXPECT_EQ(j["metrics"]["tree_cache"], "hit");
    EXPECT_EQ(j["metrics"]["trees"], 8);
    EXPECT_EQ(j["image"]["width"], 200);
    auto other = test::post_scene(c, R"({"seed": 92, "forest": {"trees": 8}, "image": {"width": 200, "height": 120}})",
                                  {{"Accept", "application/json"}});
    ASSERT_EQ(other->status, 200) << other->body;
    EXPECT_EQ(nlohmann::json::parse(other->body)["metrics"]["tree_cache"], "miss") << "another seed grows another forest";
    const std::string after = c.Get("/metrics")->body;
    EXPECT_GE(sample_of(after, "sylva_tree_cache_hits_total"), sample_of(before, "sylva_tree_cache_hits_total") + 2);
    EXPECT_GE(sample_of(after, "sylva_tree_cache_misses_total"), sample_of(before, "sylva_tree_cache_misses_total") + 2);
    EXPECT_GE(sample_of(after, "sylva_tree_cache_entries"), 2.0);
    EXPECT_GT(sample_of(after, "sylva_tree_cache_bytes"), 0.0);
    EXPECT_EQ(sample_of(after, "sylva_tree_cache_capacity_bytes"), 256.0 * 1024 * 1024);
    EXPECT_GE(sample_of(after, "sylva_tree_cache_evictions_total"), 0.0);

    http::ServerConfig off;
    off.tree_cache_mb = 0;
    test::TestServer uncached(off);
    auto oc = uncached.client();
    auto plain = test::post_scene(oc, kCachedScene);
    ASSERT_TRUE(plain);
    ASSERT_EQ(plain->status, 200) << plain->body;
    EXPECT_EQ(plain->get_header_value("Server-Timing").find("desc="), std::string::npos) << "no cache, no description";
    EXPECT_EQ(plain->body, warm->body) << "the bytes without a cache";
    const std::string off_metrics = oc.Get("/metrics")->body;
    EXPECT_EQ(sample_of(off_metrics, "sylva_tree_cache_capacity_bytes"), 0.0);
    EXPECT_EQ(sample_of(off_metrics, "sylva_tree_cache_entries"), 0.0);
}

TEST(Http, RequestIdIsEchoedOrGenerated) {
    auto c = test::shared_server().client();
    auto mine = c.Get("/healthz", {{"X-Request-ID", "abc-123_x.y"}});
    EXPECT_EQ(mine->get_header_value("X-Request-ID"), "abc-123_x.y");
    auto unsafe = c.Get("/healthz", {{"X-Request-ID", "bad id with spaces"}});
    const std::string id = unsafe->get_header_value("X-Request-ID");
    EXPECT_EQ(id.size(), 16u);
    EXPECT_NE(id, "bad id with spaces");
}

TEST(Http, AnimationIsAnsweredAsGif) {
    auto c = test::shared_server().client();
    auto r = test::post_scene(c, R"({"forest": {"trees": 3}, "wind": {"strength": 9}, "image": {"width": 96, "height": 64},
                                    "output": {"frames": 4, "fps": 8}})");
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "image/gif");
    OIIO::Filesystem::IOMemReader mem(r->body.data(), r->body.size());
    auto in = OIIO::ImageInput::open("a.gif", nullptr, &mem);
    ASSERT_TRUE(in);
    int frames = 0;
    while (in->seek_subimage(frames, 0)) ++frames;
    EXPECT_EQ(frames, 4);
    auto png = test::post_scene(c, R"({"image": {"width": 64, "height": 64}, "output": {"frames": 3, "format": "png"}})");
    EXPECT_EQ(png->status, 422);
    auto no_gif = test::post_scene(c, R"({"image": {"width": 64, "height": 64}, "output": {"frames": 3}})", {{"Accept", "image/png"}});
    EXPECT_EQ(no_gif->status, 406);
    auto too_long = test::post_scene(c, R"({"image": {"width": 1920, "height": 1080}, "output": {"frames": 120}})");
    EXPECT_EQ(too_long->status, 422);
    EXPECT_NE(too_long->body.find("/output/frames"), std::string::npos);
}

// POST /v1/benchmark: the same code as `sylva bench`, one job in the render queue.
TEST(Http, BenchmarkRunsThroughTheQueueAndAnswersJsonMarkdownOrSvg) {
    auto c = test::shared_server().client();
    c.set_read_timeout(120, 0);
    const std::string body = R"({"counts": [1, 2], "frames": 1, "width": 160, "height": 90})";
    auto r = c.Post("/v1/benchmark", body, "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    EXPECT_NE(r->get_header_value("Server-Timing").find("bench;dur="), std::string::npos);
    const auto j = nlohmann::json::parse(r->body);
    EXPECT_EQ(j["format"], "sylva-benchmark/1");
    EXPECT_EQ(j["width"], 160);
    ASSERT_EQ(j["variants"].size(), 3u);  // the default (orbit), fixed_camera and elements_only
    EXPECT_EQ(j["variants"][0]["camera"], "orbit");
    EXPECT_EQ(j["variants"][1]["name"], "fixed_camera");
    EXPECT_EQ(j["variants"][2]["name"], "elements_only");
    ASSERT_EQ(j["variants"][0]["rows"].size(), 2u);
    EXPECT_EQ(j["variants"][0]["rows"][1]["trees"], 2);
    EXPECT_TRUE(j["variants"][0]["rows"][1]["reached"].get<bool>());
    EXPECT_GT(j["variants"][0]["rows"][1]["fps"].get<double>(), 0.0);
    auto md = c.Post("/v1/benchmark", httplib::Headers{{"Accept", "text/markdown"}},
                     R"({"counts": [1], "frames": 1, "width": 160, "height": 90})", "application/json");
    ASSERT_TRUE(md);
    EXPECT_EQ(md->status, 200);
    EXPECT_NE(md->body.find("| trees |"), std::string::npos);
    auto svg = c.Post("/v1/benchmark", httplib::Headers{{"Accept", "image/svg+xml"}},
                      R"({"counts": [1], "frames": 1, "width": 160, "height": 90})", "application/json");
    ASSERT_TRUE(svg);
    EXPECT_EQ(svg->status, 200);
    EXPECT_EQ(svg->body.rfind("<svg", 0), 0u);
}

// POST /v1/benchmark with "still": true: the still benchmark, its report validating
// against schema/still-benchmark.schema.json; SVG is the FPS plot's only.
TEST(Http, StillBenchmarkAnswersTheCostOfAStillRequestByPhase) {
    auto c = test::shared_server().client();
    c.set_read_timeout(120, 0);
    auto r = c.Post("/v1/benchmark", R"({"still": true, "counts": [1, 3], "repeats": 1, "width": 160, "height": 90})", "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const auto j = nlohmann::json::parse(r->body);
    const scene::JsonSchema schema(nlohmann::json::parse(bench::still_report_schema_text()));
    for (const auto& i : schema.validate(j)) ADD_FAILURE() << i.field << ": " << i.message;
    EXPECT_EQ(j["format"], "sylva-still-benchmark/1");
    ASSERT_EQ(j["rows"].size(), 2u);
    for (const auto& row : j["rows"]) {
        ASSERT_TRUE(row["reached"].get<bool>());
        EXPECT_GT(row["elements"].get<int>(), 0);
        EXPECT_GT(row["draw_ms"].get<double>(), 0.0);
        EXPECT_GT(row["end_to_end_ms"].get<double>(), row["draw_ms"].get<double>());
        for (const char* f : {"png", "jpeg", "webp", "exr"}) EXPECT_GT(row["encode"][f]["bytes"].get<int>(), 0) << f;
    }
    EXPECT_TRUE(j["throughput"].empty()) << "the service does not measure its own throughput";
    auto md = c.Post("/v1/benchmark", httplib::Headers{{"Accept", "text/markdown"}},
                     R"({"still": true, "counts": [1], "repeats": 1, "width": 64, "height": 48})", "application/json");
    ASSERT_TRUE(md);
    EXPECT_EQ(md->status, 200) << md->body;
    EXPECT_NE(md->body.find("| trees | end to end |"), std::string::npos);
    auto svg =
        c.Post("/v1/benchmark", httplib::Headers{{"Accept", "image/svg+xml"}}, R"({"still": true, "counts": [1]})", "application/json");
    ASSERT_TRUE(svg);
    EXPECT_EQ(svg->status, 406);
}

TEST(Http, BenchmarkRefusesWhatItCannotRun) {
    auto c = test::shared_server().client();
    struct Case {
        const char* body;
        int status;
        const char* field;
    } cases[] = {
        {R"({"time_budget_s": 3000})", 422, "/time_budget_s"},  // over serve --bench-max-seconds
        {R"({"counts": [0]})", 422, "/counts/0"},
        {R"({"counts": []})", 422, "/counts"},
        {R"({"frames": 100000})", 422, "/frames"},
        {R"({"quality": {"lod": {"cull_px": -1}}})", 422, "/quality/lod/cull_px"},
        {R"({"surprise": 1})", 422, "/surprise"},
        {R"({"counts": [1)", 400, ""},
    };
    for (const auto& k : cases) {
        auto r = c.Post("/v1/benchmark", k.body, "application/json");
        ASSERT_TRUE(r) << k.body;
        EXPECT_EQ(r->status, k.status) << k.body << " → " << r->body;
        const auto j = nlohmann::json::parse(r->body);
        if (*k.field) {
            EXPECT_EQ(j["error"]["field"], k.field) << r->body;
        }
    }
    auto wrong_type = c.Post("/v1/benchmark", "{}", "text/plain");
    ASSERT_TRUE(wrong_type);
    EXPECT_EQ(wrong_type->status, 415);
    auto not_acceptable = c.Post("/v1/benchmark", httplib::Headers{{"Accept", "image/png"}}, "{}", "application/json");
    ASSERT_TRUE(not_acceptable);
    EXPECT_EQ(not_acceptable->status, 406);
}

// The training-data bundle over HTTP: by output.format or Accept, a tar of the views; bad
// ground-truth fields are 422s naming the field.
TEST(Http, TarBundleByFormatOrByAcceptAndBadFieldsNamed) {
    auto c = test::shared_server().client();
    const std::string scene = R"({"forest": {"trees": 6}, "image": {"width": 96, "height": 64},
        "cameras": [{}, {"position": [15, 6, -15], "target": [0, 5, 0]}], "output": {"masks": ["class"], "channels": ["colour", "class"]}})";
    auto res = test::post_scene(c, scene, {{"Accept", "application/x-tar"}});
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/x-tar");
    const std::string& tar = res->body;
    ASSERT_GT(tar.size(), 1024u);
    // ustar members, the first view's first: 000000.png.
    EXPECT_EQ(tar.substr(0, 10), "000000.png");
    EXPECT_EQ(tar.substr(257, 5), "ustar");
    for (const char* name : {"000000.exr", "000000.json", "000000.class.png", "000001.png", "000001.json"})
        EXPECT_NE(tar.find(name), std::string::npos) << name;
    auto by_field = test::post_scene(c, R"({"forest": {"trees": 6}, "image": {"width": 96, "height": 64},
        "cameras": [{}, {"position": [15, 6, -15], "target": [0, 5, 0]}], "output": {"format": "tar", "masks": ["class"], "channels": ["colour", "class"]}})");
    ASSERT_EQ(by_field->status, 200);
    EXPECT_EQ(by_field->body, tar) << "the same scene gives the same bundle";

    const std::pair<const char*, const char*> bad[] = {
        {R"({"cameras": []})", "/cameras"},
        {R"({"cameras": [{}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}]})",
         "/cameras"},
        {R"({"cameras": [{}, {}], "image": {"width": 4096, "height": 4096}, "output": {"frames": 4}})", "/cameras"},
        {R"({"output": {"channels": ["depth"]}})", "/output/channels/0"},
        {R"({"output": {"masks": ["class"]}})", "/output/masks"},
    };
    for (const auto& [body, field] : bad) {
        auto r = test::post_scene(c, body);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 422) << body << ": " << r->body;
        EXPECT_EQ(nlohmann::json::parse(r->body)["error"]["field"], field) << body;
    }
}

// A scene with lidar answers its scan: LAS by default, PLY or the tar by Accept or format;
// refused as a picture; its rays in the estimate.
TEST(Http, LidarAnswersAScan) {
    auto c = test::shared_server().client();
    const std::string scene = R"({"forest": {"trees": 6, "density": 300}, "wind": {"strength": 0},
        "lidar": {"scanner": "drone", "altitude_m": 40, "speed_mps": 8, "pulse_rate_hz": 10000}})";
    auto las = test::post_scene(c, scene);
    ASSERT_TRUE(las);
    ASSERT_EQ(las->status, 200) << las->body;
    EXPECT_EQ(las->get_header_value("Content-Type"), "application/vnd.las");
    ASSERT_GT(las->body.size(), 375u);
    EXPECT_EQ(las->body.substr(0, 4), "LASF");
    EXPECT_EQ(las->body[24], 1);
    EXPECT_EQ(las->body[25], 4);
    const auto points = std::stoull(las->get_header_value("X-Sylva-Points"));
    EXPECT_GT(points, 1000u);
    std::uint64_t in_header = 0;
    std::memcpy(&in_header, las->body.data() + 247, 8);
    EXPECT_EQ(in_header, points);
    EXPECT_NE(las->get_header_value("Server-Timing").find("scan;dur="), std::string::npos);
    auto ply = test::post_scene(c, scene, {{"Accept", "application/x-ply"}});
    ASSERT_EQ(ply->status, 200) << ply->body;
    EXPECT_EQ(ply->body.substr(0, 4), "ply\n");
    auto tar = test::post_scene(c, scene, {{"Accept", "application/x-tar"}});
    ASSERT_EQ(tar->status, 200) << tar->body;
    for (const char* name : {"000000.las", "000000.json", "000000.chm.tif", "000000.dsm.tif", "000000.dtm.tif"})
        EXPECT_NE(tar->body.find(name), std::string::npos) << name;
    auto picture = test::post_scene(c, scene, {{"Accept", "image/png"}});
    EXPECT_EQ(picture->status, 406) << picture->body;
    auto png = test::post_scene(c, R"({"forest": {"trees": 6}, "lidar": {}, "output": {"format": "png"}})");
    EXPECT_EQ(png->status, 422);
    EXPECT_EQ(nlohmann::json::parse(png->body)["error"]["field"], "/output/format");
    auto est = c.Post("/v1/estimate", scene, "application/json");
    ASSERT_EQ(est->status, 200) << est->body;
    const auto e = nlohmann::json::parse(est->body);
    EXPECT_EQ(e["rays"].get<std::uint64_t>(), std::stoull(las->get_header_value("X-Sylva-Rays")));
    EXPECT_GT(e["wood_triangles"].get<std::uint64_t>(), 0u);
}

TEST(Http, ExportAnswersTheForestAsGlb) {
    auto c = test::shared_server().client();
    const std::string scene = R"({"forest": {"trees": 3, "species": [{"name": "birch"}]}, "image": {"width": 320, "height": 180}})";
    auto glb = c.Post("/v1/export", scene, "application/json");
    ASSERT_TRUE(glb);
    ASSERT_EQ(glb->status, 200) << glb->body;
    EXPECT_EQ(glb->get_header_value("Content-Type"), "model/gltf-binary");
    ASSERT_GT(glb->body.size(), 20u);
    EXPECT_EQ(glb->body.substr(0, 4), "glTF");
    std::uint32_t version = 0, length = 0;
    std::memcpy(&version, glb->body.data() + 4, 4);
    std::memcpy(&length, glb->body.data() + 8, 4);
    EXPECT_EQ(version, 2u);
    EXPECT_EQ(length, glb->body.size());
    EXPECT_EQ(glb->get_header_value("X-Sylva-Trees"), "3");
    EXPECT_NE(glb->get_header_value("Server-Timing").find("build;dur="), std::string::npos);
    // The render route answers the same file when asked for it, and the ETag names it.
    auto asked = test::post_scene(c, scene, {{"Accept", "model/gltf-binary"}});
    ASSERT_EQ(asked->status, 200) << asked->body;
    EXPECT_EQ(asked->body, glb->body);
    EXPECT_EQ(asked->get_header_value("ETag"), glb->get_header_value("ETag"));
    // Refusals name their field.
    auto png = c.Post("/v1/export", R"({"forest": {"trees": 3}, "output": {"format": "png"}})", "application/json");
    EXPECT_EQ(png->status, 422);
    EXPECT_EQ(nlohmann::json::parse(png->body)["error"]["field"], "/output/format");
    auto big = c.Post("/v1/export", R"({"forest": {"trees": 40}, "output": {"gltf": {"max_mb": 1}}})", "application/json");
    EXPECT_EQ(big->status, 422);
    EXPECT_EQ(nlohmann::json::parse(big->body)["error"]["field"], "/output/gltf/max_mb");
    auto bad = c.Post("/v1/export", R"({"output": {"gltf": {"flat": 3}}})", "application/json");
    EXPECT_EQ(bad->status, 422);
    EXPECT_EQ(nlohmann::json::parse(bad->body)["error"]["field"], "/output/gltf/flat");
    auto est = c.Post("/v1/estimate", R"({"forest": {"trees": 3, "species": [{"name": "birch"}]}, "output": {"format": "glb"}})",
                      "application/json");
    ASSERT_EQ(est->status, 200) << est->body;
    const double estimated = nlohmann::json::parse(est->body)["gltf_bytes"].get<double>();
    EXPECT_NEAR(estimated / double(glb->body.size()), 1.0, 0.25);
}

namespace {

// This process's resident memory (the test server runs in it), MiB.
double resident_mib() {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
    return -1;
}

}  // namespace

// The largest forest a request may hold (100 000 trees) over HTTP, at 64×48: the estimate
// answers what admission will decide, the render decides the same (accepted here: the
// frame is a PNG of the size whose EXR's id channel shows trees; refused, it would be 422
// over_budget naming the estimate's field), and the process holds at most 512 MiB more
// afterwards. One species and a camera near the forest's corner with a 200 m far plane keep
// it cheap: the 8 representatives grow once, and only the trees in reach are drawn.
TEST(Http, AHundredThousandTreesAreEstimatedAdmittedAndRenderedInBoundedMemory) {
    auto c = test::shared_server().client();
    const std::string scene = R"({"forest": {"trees": 100000, "species": [{"name": "oak"}]},
        "camera": {"position": [-1290, 30, -1290], "target": [-1200, 0, -1200], "far": 200},
        "image": {"width": 64, "height": 48}})";
    const double rss_before = resident_mib();
    ASSERT_GT(rss_before, 0) << "no VmRSS in /proc/self/status";
    auto est = c.Post("/v1/estimate", scene, "application/json");
    ASSERT_TRUE(est);
    ASSERT_EQ(est->status, 200) << est->body;
    const auto e = nlohmann::json::parse(est->body);
    EXPECT_EQ(e["kind"], "scene");
    EXPECT_EQ(e["frames"], 1);
    EXPECT_FALSE(e["device"].get<std::string>().empty());
    EXPECT_GT(e["triangles"].get<double>(), 0);
    EXPECT_GE(e["pixels"].get<double>(), 64.0 * 48);
    EXPECT_GT(e["work_s"].get<double>(), 0);
    EXPECT_NEAR(e["work_s"].get<double>(), e["geometry_s"].get<double>() + e["fill_s"].get<double>() + e["cpu_s"].get<double>(), 1e-6);
    EXPECT_GT(e["device_bytes"].get<double>(), 64.0 * 48 * 4);
    const bool admitted = e["admitted"].get<bool>();
    if (admitted) {
        EXPECT_TRUE(e["refusal"].is_null()) << e.dump();
        EXPECT_LE(e["device_bytes"].get<double>(), e["budget"]["device_bytes"].get<double>());
        EXPECT_LE(e["work_s"].get<double>(), e["budget"]["work_s"].get<double>());
    } else {
        EXPECT_EQ(e["refusal"]["status"], 422) << e.dump();
        EXPECT_EQ(e["refusal"]["code"], "over_budget") << e.dump();
    }
    auto r = test::post_scene(c, scene);
    ASSERT_TRUE(r);
    if (!admitted) {
        // Refused as the estimate said, before anything was posed.
        ASSERT_EQ(r->status, 422) << r->body;
        const auto err = nlohmann::json::parse(r->body)["error"];
        EXPECT_EQ(err["code"], "over_budget");
        EXPECT_EQ(err["field"], e["refusal"]["field"]);
    } else {
        ASSERT_EQ(r->status, 200) << r->body;
        EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
        const auto img = decode(r->body, "frame.png");
        EXPECT_EQ(img.width, 64);
        EXPECT_EQ(img.height, 48);
        // Which pixels are trees: the same scene as EXR, its id channel (the forest and the
        // bakes from the first request: a cache hit).
        auto exr = test::post_scene(c, scene, {{"Accept", "image/x-exr"}});
        ASSERT_TRUE(exr);
        ASSERT_EQ(exr->status, 200) << exr->body;
        const auto ids = decode(exr->body, "frame.exr");
        ASSERT_EQ(ids.width, 64);
        const int id = int(std::find(ids.names.begin(), ids.names.end(), "id") - ids.names.begin());
        ASSERT_LT(id, ids.channels) << "no id channel in the EXR";
        std::size_t tree_px = 0;
        for (std::size_t p = 0; p < std::size_t(ids.width) * std::size_t(ids.height); ++p)
            tree_px += ids.pixels[std::size_t(ids.channels) * p + std::size_t(id)] != 0.0f;
        EXPECT_GT(tree_px, std::size_t(64 * 48 / 10)) << "trees cover under a tenth of the frame";
        // The PNG is not one flat colour either.
        std::set<float> reds;
        for (std::size_t i = 0; i < img.pixels.size(); i += std::size_t(img.channels)) reds.insert(img.pixels[i]);
        EXPECT_GT(reds.size(), 8u);
    }
    const double rss_after = resident_mib();
    std::printf("100 000 trees: VmRSS %.0f MiB before, %.0f MiB after\n", rss_before, rss_after);
    EXPECT_LT(rss_after - rss_before, 512.0) << "VmRSS " << rss_before << " MiB before, " << rss_after << " MiB after";
}
