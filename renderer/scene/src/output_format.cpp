// The table of output formats' lookups and the limits a scene meets to be delivered in one
// (see output_format.h).
#include "sylva/scene/output_format.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "sylva/scene/scene.h"

namespace sylva::scene {

const OutputFormatInfo& output_format_info(OutputFormat f) {
    for (const auto& i : kOutputFormats)
        if (i.value == f) return i;
    throw std::invalid_argument("no output format chosen");
}

namespace {
// Every format's extensions in table order, as (format, extension) pairs.
std::vector<std::pair<const OutputFormatInfo*, std::string_view>> extensions() {
    std::vector<std::pair<const OutputFormatInfo*, std::string_view>> out;
    for (const auto& i : kOutputFormats)
        for (std::string_view rest = i.extensions; !rest.empty();) {
            const auto space = rest.find(' ');
            out.emplace_back(&i, rest.substr(0, space));
            rest = space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
        }
    return out;
}
}  // namespace

const OutputFormatInfo* output_format_by_extension(std::string_view extension) {
    for (const auto& [info, ext] : extensions())
        if (!extension.empty() && ext == extension) return info;
    return nullptr;
}

std::string output_extensions_list() {
    std::vector<std::string_view> all;
    for (const auto& e : extensions()) all.push_back(e.second);
    std::string out;
    for (std::size_t k = 0; k < all.size(); ++k) out += (k == 0 ? "" : k + 1 == all.size() ? " or " : ", ") + std::string(all[k]);
    return out;
}

std::vector<SchemaIssue> delivery_issues(const SceneSpec& spec, OutputFormat f, bool sequence) {
    std::vector<SchemaIssue> issues;
    const OutputFormatInfo& info = output_format_info(f);
    const std::string name(info.name);
    if (spec.lidar) {
        if (!info.scan) issues.push_back({"/output/format", "a scene with lidar answers its scan: las, ply or tar, not " + name});
        return issues;
    }
    if (info.model) return issues;  // the forest itself: every frame of every view (the first camera's in the file)
    if (!info.picture) issues.push_back({"/lidar", name + " output is a LiDAR scan: give the scene a lidar block"});
    if (info.one_sample && spec.image.msaa != 1)
        issues.push_back({"/image/msaa", "must be 1 for " + name + " output (its depth, id and other channels need one sample per pixel)"});
    if (!info.bundle && spec.coco) issues.push_back({"/output/coco", "COCO annotations come in the tar bundle: set output.format to tar"});
    if (!info.bundle && spec.masks) issues.push_back({"/output/masks", "masks come in the tar bundle: set output.format to tar"});
    const std::uint64_t views = std::uint64_t(spec.frames) * spec.cameras.size();
    if (!info.every_view && !sequence && views > 1)
        issues.push_back({spec.frames > 1 ? "/output/frames" : "/cameras",
                          "the scene has " + std::to_string(views) + " views (frames × cameras) and a " + name +
                              " holds one: answer it as gif or tar, or write a numbered sequence with the CLI (-o frame_%04d" +
                              std::string(info.extensions.substr(0, info.extensions.find(' '))) + ")"});
    return issues;
}

}  // namespace sylva::scene
