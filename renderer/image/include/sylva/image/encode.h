#pragma once
// Encoding frames in memory (PNG 8-bit sRGB, EXR half RGBA + Z + id, animated GIF) and
// loading the image assets (bark exemplars into Wang-tile libraries, the foliage) with
// OpenImageIO. No Vulkan: frames arrive as render::RenderedImage.
#include <cstdint>
#include <string>
#include <vector>

#include "sylva/frame/rendered_image.h"

namespace sylva::image {

// Linear half RGBA → 8-bit sRGB RGBA: exposure, filmic tone curve, sRGB; row 0 at the top.
std::vector<std::uint8_t> to_srgb8(const render::RenderedImage& img, float exposure);

// PNG, 8-bit sRGB RGBA. Throws std::runtime_error with OpenImageIO's message.
std::vector<unsigned char> encode_png(const render::RenderedImage& img, float exposure);

// OpenEXR: R, G, B, A (half, linear), Z (float32, view distance in metres, +inf where
// nothing was hit) and id (uint32: tree index + 1, 0 = no tree). Needs img.has_aux.
std::vector<unsigned char> encode_exr(const render::RenderedImage& img);

// Animated GIF, one subimage per frame, at `fps` (OpenImageIO's GIF writer quantises each
// frame to 256 colours). All frames must have the same size.
std::vector<unsigned char> encode_gif(const std::vector<render::RenderedImage>& frames, float exposure, float fps);

}  // namespace sylva::image

#include <filesystem>

#include "sylva/model/leaf_cloud.h"
#include "sylva/texture/bark_library.h"

namespace sylva::image {

// Every image OpenImageIO reads in `dir` (PNG, JPEG, EXR, TIFF, …) is a bark exemplar named
// by its file stem; its Wang tiles, one set per configuration in `configs` (the first is
// the default), come from `cache_dir` or are synthesized and stored there (bounded to
// cache_bytes). Throws std::runtime_error naming a file it cannot read or an exemplar
// smaller than the largest tile.
texture::BarkLibrary load_bark_library(const std::filesystem::path& dir, const std::filesystem::path& cache_dir,
                                       std::uint64_t cache_bytes, const std::vector<texture::WangParams>& configs);

// The leaf cloud (dir/leafcloud.gltf) and its texture (dir/leaf.png, RGBA, square). Throws
// model::AssetError / std::runtime_error naming the file.
model::Foliage load_foliage(const std::filesystem::path& dir);

// Every tile size × edge colour count a scene may ask for (texture::kBarkTileSizes ×
// kBarkEdgeColours), the default first.
std::vector<texture::WangParams> shipped_bark_configs();

}  // namespace sylva::image
