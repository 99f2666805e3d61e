// /openapi.json names every route, and the server and the schema it publishes agree on a
// corpus of valid and invalid requests.
#include <nlohmann/json.hpp>

#include "server_support.h"
#include "sylva/api/openapi.h"
#include "sylva/model/forest.h"
#include "sylva/scene/json_schema.h"

using namespace sylva;

TEST(HttpSchema, OpenApiIsValidJsonAndNamesEveryRoute) {
    auto c = test::shared_server().client();
    auto r = c.Get("/openapi.json");
    ASSERT_EQ(r->status, 200);
    const auto doc = nlohmann::json::parse(r->body);
    EXPECT_EQ(doc["openapi"], "3.1.0");
    for (const char* p : {"/v1/render", "/healthz", "/readyz", "/metrics", "/openapi.json", "/"})
        EXPECT_TRUE(doc["paths"].contains(p)) << p;
    for (const char* status : {"200", "304", "400", "401", "406", "411", "413", "415", "422", "503"})
        EXPECT_TRUE(doc["paths"]["/v1/render"]["post"]["responses"].contains(status)) << status;
    EXPECT_EQ(doc["paths"]["/v1/render"]["post"]["requestBody"]["content"]["application/json"]["schema"]["$ref"],
              "#/components/schemas/Scene");
}

TEST(HttpSchema, ServerAndPublishedSchemaAgreeOnACorpus) {
    auto c = test::shared_server().client();
    const auto doc = nlohmann::json::parse(c.Get("/openapi.json")->body);
    const scene::JsonSchema published(api::scene_schema_from_openapi(doc));
    const std::string over_the_limit = R"({"forest": {"trees": )" + std::to_string(model::kMaxTreesPerForest + 1) + "}}";
    const std::vector<std::string> corpus = {
        R"({})",
        R"({"seed": 5, "forest": {"trees": 3}, "image": {"width": 64, "height": 48}})",
        R"({"forest": {"trees": 2, "species": [{"name": "oak", "weight": 3}]}, "image": {"width": 40, "height": 40}})",
        R"({"camera": {"position": [-20, 5, -20], "target": [0, 3, 0], "fov_deg": 60}, "forest": {"trees": 2}, "image": {"width": 48, "height": 32}})",
        R"({"light": {"sun_direction": [0.2, 1, 0.1], "ambient": 0.3}, "forest": {"trees": 1}, "image": {"width": 32, "height": 32}})",
        R"({"quality": {"batching": "per_element"}, "forest": {"trees": 1}, "image": {"width": 32, "height": 32}})",
        R"({"output": {"format": "exr"}, "forest": {"trees": 1}, "image": {"width": 32, "height": 32}})",
        R"({"image": {"width": 4097}})",
        R"({"image": {"width": 15}})",
        R"({"image": {"msaa": 8}})",
        R"({"image": {"height": 100.5}})",
        R"({"seed": -3})",
        R"({"seed": "7"})",
        R"({"forest": {"trees": 0}})",
        over_the_limit,  // one tree over the limit: refused before anything is grown
        R"({"forest": {"spacing": 0}})",
        R"({"forest": {"area": {"width": 10}}})",
        R"({"forest": {"species": []}})",
        R"({"forest": {"species": [{"name": "Oak!"}]}})",
        R"({"camera": {"fov_deg": 0}})",
        R"({"camera": {"up": [0, 1]}})",
        R"({"light": {"sun_colour": [1, 1, -1]}})",
        R"({"light": {"haze": 2}})",
        R"({"quality": {"batching": "magic"}})",
        R"({"output": {"format": "jpeg"}})",
        R"({"unknown": 1})",
        R"({"image": {"width": 64, "colour": "red"}})",
        R"([])",
        R"("scene")",
    };
    for (const auto& body : corpus) {
        const bool schema_ok = published.validate(nlohmann::json::parse(body)).empty();
        auto r = test::post_scene(c, body, {{"Accept", "image/png, image/x-exr"}});
        ASSERT_TRUE(r) << body;
        EXPECT_EQ(r->status == 200, schema_ok) << body << " → " << r->status << " " << r->body;
        if (!schema_ok) {
            EXPECT_EQ(r->status, 422) << body;
        }
    }
    // The forest's limit, by name: the field and the range allowed.
    auto over = test::post_scene(c, over_the_limit);
    ASSERT_TRUE(over);
    ASSERT_EQ(over->status, 422) << over->body;
    const auto e = nlohmann::json::parse(over->body)["error"];
    EXPECT_EQ(e["code"], "invalid_scene");
    EXPECT_EQ(e["field"], "/forest/trees") << over->body;
    EXPECT_NE(e["message"].get<std::string>().find(std::to_string(model::kMaxTreesPerForest)), std::string::npos) << over->body;
}
