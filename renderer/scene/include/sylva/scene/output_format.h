#pragma once
// The table of output formats (output.format): each one's name, media type, file extensions
// and limits, written once. Its encoder and what its frames read back are image::Delivery's.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sylva/scene/json_schema.h"

namespace sylva::scene {

enum class OutputFormat : std::uint8_t { Unset, Png, Jpeg, Webp, Exr, Gif, Tar, Las, Ply, Glb };

struct OutputFormatInfo {
    OutputFormat value;
    std::string_view name;        // output.format
    std::string_view media_type;  // Content-Type and Accept
    std::string_view extensions;  // file extensions, space-separated, the usual one first
    bool every_view = false;      // one file holds every frame of every camera (else one view a file)
    bool one_sample = false;      // its channels need one sample per pixel (image.msaa 1)
    bool bundle = false;          // carries the masks and COCO annotations (output.masks, output.coco)
    bool scan = false;            // a LiDAR scan's file (lidar; tar carries one too)
    bool picture = true;          // a rendered picture's file
    bool model = false;           // the forest itself as a 3D model (glTF binary; gltf::export_forest)
};

inline constexpr OutputFormatInfo kOutputFormats[] = {
    {OutputFormat::Png, "png", "image/png", ".png"},
    {OutputFormat::Jpeg, "jpeg", "image/jpeg", ".jpg .jpeg"},
    {OutputFormat::Webp, "webp", "image/webp", ".webp"},
    {OutputFormat::Exr, "exr", "image/x-exr", ".exr", false, true},
    {OutputFormat::Gif, "gif", "image/gif", ".gif", true},
    {OutputFormat::Tar, "tar", "application/x-tar", ".tar", true, true, true, true},
    {OutputFormat::Las, "las", "application/vnd.las", ".las", true, false, false, true, false},
    {OutputFormat::Ply, "ply", "application/x-ply", ".ply", true, false, false, true, false},
    {OutputFormat::Glb, "glb", "model/gltf-binary", ".glb", true, false, false, false, false, true},
};
constexpr const auto& names_of(OutputFormat) { return kOutputFormats; }

// The entry of `f`; throws std::invalid_argument for Unset.
const OutputFormatInfo& output_format_info(OutputFormat f);
// The format a file name's extension names (".png", case as written), or nullptr.
const OutputFormatInfo* output_format_by_extension(std::string_view extension);
// Every extension of the table, for messages: ".png, .jpg, .jpeg, … or .tar".
std::string output_extensions_list();

struct SceneSpec;
// Why `spec` cannot be delivered as `f` (empty: it can): a LiDAR scan (lidar) in a format
// that is not a scan's (las, ply, tar), a scan's format without one, image.msaa for a format that
// needs one sample, masks and COCO annotations outside the bundle, an animation (frames ×
// cameras > 1) in a one-view format unless `sequence` (one file a view, the CLI's
// numbered files).
std::vector<SchemaIssue> delivery_issues(const SceneSpec& spec, OutputFormat f, bool sequence);

}  // namespace sylva::scene
