// The table of output formats and the deliveries made from it: names against the schema,
// extensions, limits, and what each format reads back.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sylva/image/output.h"
#include "sylva/scene/scene.h"

using namespace sylva;
using scene::OutputFormat;

namespace {

std::vector<std::string> schema_enum(const std::string& pointer) {
    const auto& raw = scene::scene_schema().raw();
    const auto& node = raw.at(nlohmann::json::json_pointer(pointer));
    return node.at("enum").get<std::vector<std::string>>();
}

template <class E, std::size_t N>
std::vector<std::string> table_names(const scene::EnumName<E> (&table)[N]) {
    std::vector<std::string> out;
    for (const auto& n : table) out.emplace_back(n.name);
    return out;
}

std::vector<scene::SchemaIssue> issues(const std::string& json, OutputFormat f, bool sequence = false) {
    nlohmann::json j = nlohmann::json::parse(json);
    return scene::delivery_issues(scene::parse_scene_json(j), f, sequence);
}

}  // namespace

TEST(OutputTable, NamesAreTheSchemasEnumsInOrder) {
    std::vector<std::string> formats;
    for (const auto& f : scene::kOutputFormats) formats.emplace_back(f.name);
    EXPECT_EQ(formats, schema_enum("/properties/output/properties/format"));
    EXPECT_EQ(table_names(scene::kFoliageModeNames), schema_enum("/properties/quality/properties/foliage"));
    EXPECT_EQ(table_names(scene::kBatchingNames), schema_enum("/properties/quality/properties/batching"));
    for (const auto& f : scene::kOutputFormats) {
        EXPECT_EQ(scene::name_of(f.value), f.name);
        EXPECT_EQ(scene::value_of<OutputFormat>(f.name), f.value);
    }
    EXPECT_EQ(scene::value_of<scene::FoliageMode>("billboard"), scene::FoliageMode::Billboard);
    EXPECT_FALSE(scene::value_of<scene::FoliageMode>("leaves"));
    EXPECT_TRUE(scene::name_of(OutputFormat::Unset).empty());
    EXPECT_THROW(scene::output_format_info(OutputFormat::Unset), std::invalid_argument);
}

TEST(OutputTable, ExtensionsNameTheirFormat) {
    EXPECT_EQ(scene::output_format_by_extension(".jpg")->value, OutputFormat::Jpeg);
    EXPECT_EQ(scene::output_format_by_extension(".jpeg")->value, OutputFormat::Jpeg);
    EXPECT_EQ(scene::output_format_by_extension(".tar")->value, OutputFormat::Tar);
    EXPECT_EQ(scene::output_format_by_extension(".exr")->value, OutputFormat::Exr);
    EXPECT_EQ(scene::output_format_by_extension(".jp"), nullptr);
    EXPECT_EQ(scene::output_format_by_extension(".PNG"), nullptr);
    EXPECT_EQ(scene::output_format_by_extension(""), nullptr);
    EXPECT_EQ(scene::output_extensions_list(), ".png, .jpg, .jpeg, .webp, .exr, .gif, .tar, .las, .ply or .glb");
}

TEST(OutputTable, LimitsNameTheirField) {
    EXPECT_TRUE(issues(R"({"image": {"msaa": 4}})", OutputFormat::Png).empty());
    const auto exr = issues(R"({"image": {"msaa": 4}})", OutputFormat::Exr);
    ASSERT_EQ(exr.size(), 1u);
    EXPECT_EQ(exr[0].field, "/image/msaa");
    EXPECT_NE(exr[0].message.find("exr"), std::string::npos);
    EXPECT_EQ(issues(R"({"image": {"msaa": 4}})", OutputFormat::Tar).at(0).field, "/image/msaa");
    EXPECT_EQ(issues(R"({"output": {"coco": true}})", OutputFormat::Png).at(0).field, "/output/coco");
    EXPECT_EQ(issues(R"({"output": {"masks": ["id"]}})", OutputFormat::Exr).at(0).field, "/output/masks");
    EXPECT_TRUE(issues(R"({"output": {"masks": ["id"], "coco": true}})", OutputFormat::Tar).empty());
    // Several views: one file holds them (gif, tar), or one a file (a sequence).
    EXPECT_EQ(issues(R"({"output": {"frames": 3}})", OutputFormat::Png).at(0).field, "/output/frames");
    EXPECT_EQ(issues(R"({"cameras": [{}, {"position": [9, 9, 9], "target": [0, 0, 0]}]})", OutputFormat::Webp).at(0).field, "/cameras");
    EXPECT_TRUE(issues(R"({"output": {"frames": 3}})", OutputFormat::Png, true).empty());
    EXPECT_TRUE(issues(R"({"output": {"frames": 3}})", OutputFormat::Gif).empty());
    EXPECT_TRUE(issues(R"({"output": {"frames": 3}})", OutputFormat::Tar).empty());
    // An explicit output.format is held to them when the scene is read.
    EXPECT_THROW(scene::parse_scene(R"({"output": {"format": "png", "masks": ["id"]}})"), scene::SceneError);
    EXPECT_NO_THROW(scene::parse_scene(R"({"output": {"format": "png", "frames": 3}})")) << "a CLI sequence";
}

TEST(Delivery, ReadsBackWhatItsEncoderUses) {
    const auto plain = scene::parse_scene("{}");
    const auto png = image::deliver(plain, OutputFormat::Unset);
    EXPECT_EQ(png.format, OutputFormat::Png);
    EXPECT_TRUE(png.readback.colour8);
    EXPECT_FALSE(png.readback.linear || png.readback.aux || png.readback.ground_truth || png.readback.tree_boxes);
    EXPECT_EQ(png.media_type(), "image/png");
    for (auto f : {OutputFormat::Jpeg, OutputFormat::Webp, OutputFormat::Gif}) {
        const auto r = image::readback_of(f, plain);
        EXPECT_TRUE(r.colour8 && !r.linear && !r.aux) << scene::name_of(f);
    }
    const auto exr = image::deliver(plain, OutputFormat::Exr);
    EXPECT_TRUE(exr.readback.linear && exr.readback.aux && !exr.readback.colour8 && !exr.readback.ground_truth);
    const auto normals = scene::parse_scene(R"({"output": {"channels": ["colour", "normal"]}})");
    EXPECT_TRUE(image::readback_of(OutputFormat::Exr, normals).ground_truth);
    EXPECT_FALSE(image::readback_of(OutputFormat::Png, normals).ground_truth) << "a PNG has no channels";
    const auto tar = image::deliver(plain, OutputFormat::Tar);
    EXPECT_TRUE(tar.readback.colour8 && tar.readback.linear && tar.readback.aux && tar.readback.ground_truth && tar.readback.tree_boxes);
    EXPECT_EQ(tar.media_type(), "application/x-tar");
    // An animation defaults to a GIF; the JSON envelope is a media type of its own.
    auto gif = image::deliver(scene::parse_scene(R"({"output": {"frames": 2}})"), OutputFormat::Unset);
    EXPECT_EQ(gif.format, OutputFormat::Gif);
    gif.envelope = true;
    EXPECT_EQ(gif.media_type(), "application/json");
    try {
        (void)image::deliver(scene::parse_scene(R"({"image": {"msaa": 4}})"), OutputFormat::Exr);
        ADD_FAILURE() << "EXR with MSAA was delivered";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(e.issues().at(0).field, "/image/msaa");
    }
}
