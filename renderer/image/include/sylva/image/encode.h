#pragma once
// Encoding frames in memory — PNG (8-bit sRGB, libdeflate), JPEG (libjpeg-turbo), WebP
// (libwebp), EXR (half RGBA + Z + id) and animated GIF (OpenImageIO) — and loading the
// image assets (bark exemplars into Wang-tile libraries, the foliage) with OpenImageIO. No
// Vulkan: frames arrive as render::RenderedImage. Every encoder is deterministic: the same
// frame and options give the same bytes.
#include <cstdint>
#include <string>
#include <vector>

#include "sylva/frame/rendered_image.h"

namespace sylva::render {
struct DerivedChannels;
}

namespace sylva::image {

// Linear half RGBA → 8-bit sRGB RGBA: exposure, filmic tone curve, sRGB; row 0 at the top.
// The host's version of the device's tone map pass (shaders/tone.frag), for frames read
// back linear only.
std::vector<std::uint8_t> to_srgb8(const render::RenderedImage& img, float exposure);

// The frame's 8-bit sRGB RGBA: the device-tone-mapped img.rgba8 when it was read back
// (`exposure` was applied on the device), else to_srgb8 of the linear colour into `scratch`.
const std::vector<std::uint8_t>& colour8(const render::RenderedImage& img, float exposure, std::vector<std::uint8_t>& scratch);

// PNG of 8-bit sRGB: RGB when every alpha is 255 (a rendered frame's always is), else RGBA;
// Sub filter, deflate level 1, an sRGB chunk. Throws std::invalid_argument for an empty frame.
std::vector<unsigned char> encode_png_rgba8(const std::uint8_t* rgba, std::uint32_t width, std::uint32_t height);
std::vector<unsigned char> encode_png(const render::RenderedImage& img, float exposure);
// PNG of raw samples (masks): grey (1 channel) or RGB (3), 8 or 16 bits (host-order
// uint16), no filter, no colour space chunk. Throws std::invalid_argument for other shapes.
std::vector<unsigned char> encode_png_samples(const void* samples, std::uint32_t width, std::uint32_t height, int channels, int bits);

// JPEG (baseline, 4:2:0 chroma below quality 95, 4:4:4 from it) and lossy WebP (method 2)
// of the 8-bit frame; quality 1–100. Throws std::invalid_argument for a quality outside it,
// std::runtime_error with the library's message.
std::vector<unsigned char> encode_jpeg(const render::RenderedImage& img, float exposure, int quality);
std::vector<unsigned char> encode_webp(const render::RenderedImage& img, float exposure, int quality);

// Lossless EXR compressions (the channels come back bit for bit), by their OpenEXR names.
inline constexpr const char* kExrCompressions[] = {"none", "rle", "zips", "zip", "piz"};
// The default, chosen by measurement at 1280×720 (2 cores, OpenImageIO's writer, the
// machine busy): rle 31–45 ms / 6.6 MB; zip 126–260 ms / 5.2 MB; piz 75–240 ms / 5.6 MB;
// zips 159–190 ms / 5.5 MB; none 4 ms / 14.8 MB. The view distance (float) dominates and
// compresses poorly whatever the method. Written with OpenEXR on both cores, rle takes 18 ms.
inline constexpr const char* kDefaultExrCompression = "rle";

// OpenEXR: R, G, B, A (half, linear), Z (float32, view distance in metres, +inf where
// nothing was hit) and id (uint32: tree index + 1, 0 = no tree). Needs img.has_aux.
// `compression`: one of kExrCompressions (else std::invalid_argument).
std::vector<unsigned char> encode_exr(const render::RenderedImage& img, const std::string& compression = kDefaultExrCompression);
// The channels of `channels` (scene::Channel bits, output.channels): colour R G B A, Z, id
// (tree index + 1, its foliage and trunk bits cleared), class, species, N.X N.Y N.Z. class,
// species and normal come from `derived` (render::derive_channels), id too when given.
std::vector<unsigned char> encode_exr(const render::RenderedImage& img, const std::string& compression, std::uint32_t channels,
                                      const render::DerivedChannels* derived);

// Sets up what the encoders share process-wide (OpenEXR's global thread pool, one thread a
// core). Call it once on the thread that starts the others (the service's constructor):
// made lazily by whichever encoding thread came first, the pool's creation is invisible to
// the threads OpenImageIO reads EXRs on (ThreadSanitizer reports it). Later calls do nothing.
void init_encoders();

// Every format a frame is answered in, and what each encoder is told.
enum class Format { Png, Jpeg, Webp, Exr, Gif };
const char* format_name(Format f);  // "png", "jpeg", "webp", "exr", "gif"
struct EncodeOptions {
    float exposure = 1.0f;  // the host tone map's, for frames read back linear only
    int quality = 90;       // jpeg, webp
    std::string exr_compression = kDefaultExrCompression;
    float fps = 12.0f;      // gif
};
// The still formats encode frames.front(); gif encodes them all. The service, the CLI and
// the benchmark all encode through this.
std::vector<unsigned char> encode(Format format, const std::vector<render::RenderedImage>& frames, const EncodeOptions& options);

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
