// Each output format's readback and encoder, and the delivery of a scene (see output.h).
#include "sylva/image/output.h"

#include <stdexcept>

#include "sylva/image/bundle.h"
#include "sylva/image/encode.h"
#include "sylva/image/scan_files.h"

namespace sylva::image {

scene::OutputFormat default_format(const scene::SceneSpec& spec) {
    if (spec.lidar) return scene::OutputFormat::Las;
    return std::uint64_t(spec.frames) * spec.cameras.size() > 1 ? scene::OutputFormat::Gif : scene::OutputFormat::Png;
}

frame::Readback readback_of(scene::OutputFormat format, const scene::SceneSpec& spec) {
    frame::Readback r;  // the 8-bit frame tone-mapped on the device alone
    r.linear = r.aux = false;
    if (format == scene::OutputFormat::Glb) {  // the forest itself: no frame
        r.colour8 = false;
        r.model = true;
        return r;
    }
    if (spec.lidar) {  // a scan: no frame; its tar has the canopy rasters
        r.colour8 = false;
        r.rasters = format == scene::OutputFormat::Tar;
        return r;
    }
    switch (format) {
        case scene::OutputFormat::Exr:  // the linear colour, depth, id, and the targets its channels derive from
            r.colour8 = false;
            r.linear = r.aux = true;
            r.ground_truth = (spec.channels & (scene::kNormal | scene::kMotion)) != 0;
            break;
        case scene::OutputFormat::Tar:  // everything the bundle's members are made of
            r.linear = r.aux = r.ground_truth = r.tree_boxes = true;
            break;
        default: break;
    }
    return r;
}

Delivery deliver(const scene::SceneSpec& spec, scene::OutputFormat format, bool sequence) {
    Delivery d;
    d.format = format == scene::OutputFormat::Unset ? default_format(spec) : format;
    d.sequence = sequence;
    if (auto issues = scene::delivery_issues(spec, d.format, sequence); !issues.empty()) throw scene::SceneError(std::move(issues));
    d.readback = readback_of(d.format, spec);
    return d;
}

std::vector<unsigned char> encode(const Delivery& d, const frame::SceneResult& r, const scene::SceneSpec& spec,
                                  const model::ElementSet& elements, const model::SpeciesLibrary& species, std::size_t view) {
    if (r.scan) return encode_scan(d.format, r, spec, elements, species);
    if (d.format == scene::OutputFormat::Glb) {
        if (!r.model) throw std::invalid_argument("no forest model to encode (the plan did not export one)");
        return {r.model->glb.begin(), r.model->glb.end()};
    }
    if (view >= r.frames.size()) throw std::invalid_argument("no view " + std::to_string(view) + " to encode");
    const frame::RenderedImage& one = r.frames[view];
    switch (d.format) {
        case scene::OutputFormat::Png: return encode_png(one, spec.image.exposure);
        case scene::OutputFormat::Jpeg: return encode_jpeg(one, spec.image.exposure, spec.quality);
        case scene::OutputFormat::Webp: return encode_webp(one, spec.image.exposure, spec.quality);
        case scene::OutputFormat::Exr: return encode_exr_view(r, view, spec);
        case scene::OutputFormat::Gif: return encode_gif(r.frames, spec.image.exposure, spec.fps);
        case scene::OutputFormat::Tar: return encode_bundle(r, spec, elements, species);
        case scene::OutputFormat::Las:
        case scene::OutputFormat::Ply:
        case scene::OutputFormat::Glb:
        case scene::OutputFormat::Unset: break;
    }
    throw std::invalid_argument("no output format chosen");
}

}  // namespace sylva::image
