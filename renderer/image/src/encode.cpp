// The GIF encoder through OpenImageIO in memory, the host tone map, and the bark and
// foliage asset loaders (see encode.h). PNG: png.cpp; JPEG and WebP: lossy.cpp; EXR: exr.cpp.
#include "sylva/image/encode.h"

#include <algorithm>

#include "sylva/texture/colour.h"
#include "sylva/texture/tile_cache.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <glm/gtc/packing.hpp>

namespace sylva::image {

namespace {

// Filmic tone curve (Narkowicz's fit of ACES): keeps bright bark and sky from clipping.
float tone(float x) { return x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f); }

std::uint8_t srgb8(float linear) { return texture::linear_to_srgb8(tone(std::max(linear, 0.0f))); }

}  // namespace

std::vector<std::uint8_t> to_srgb8(const render::RenderedImage& img, float exposure) {
    // Every half-float bit pattern through exposure, tone curve and sRGB once (64 K entries),
    // instead of a pow per texel.
    std::vector<std::uint8_t> lut(65536);
    for (std::uint32_t h = 0; h < 65536; ++h) {
        const float v = glm::unpackHalf1x16(static_cast<std::uint16_t>(h));
        lut[h] = std::isfinite(v) ? srgb8(v * exposure) : std::uint8_t(v > 0.0f ? 255 : 0);
    }
    const std::size_t px = std::size_t(img.width) * img.height;
    std::vector<std::uint8_t> out(px * 4);
    for (std::size_t i = 0; i < px; ++i) {
        for (int c = 0; c < 3; ++c) out[4 * i + c] = lut[img.rgba_half[4 * i + c]];
        out[4 * i + 3] = 255;
    }
    return out;
}

const std::vector<std::uint8_t>& colour8(const render::RenderedImage& img, float exposure, std::vector<std::uint8_t>& scratch) {
    const std::size_t px = std::size_t(img.width) * img.height;
    if (img.rgba8.size() == px * 4) return img.rgba8;
    if (img.rgba_half.size() != px * 4) throw std::invalid_argument("the frame has no colour read back");
    scratch = to_srgb8(img, exposure);
    return scratch;
}

std::vector<unsigned char> encode_gif(const std::vector<render::RenderedImage>& frames, float exposure, float fps) {
    if (frames.empty()) throw std::invalid_argument("a GIF needs at least one frame");
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput proxy(bytes);
    auto out = OIIO::ImageOutput::create("frames.gif", &proxy);
    if (!out) throw std::runtime_error(std::string("no OpenImageIO writer for GIF: ") + OIIO::geterror());
    OIIO::ImageSpec spec(static_cast<int>(frames[0].width), static_cast<int>(frames[0].height), 4, OIIO::TypeDesc::UINT8);
    const int rate[2] = {static_cast<int>(std::lround(fps * 100.0f)), 100};
    spec.attribute("FramesPerSecond", OIIO::TypeRational, rate);
    spec.attribute("oiio:Movie", 1);
    spec.attribute("gif:LoopCount", 0);
    std::vector<OIIO::ImageSpec> specs(frames.size(), spec);
    if (!out->open("frames.gif", static_cast<int>(specs.size()), specs.data()))
        throw std::runtime_error("cannot encode GIF: " + out->geterror());
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (frames[i].width != frames[0].width || frames[i].height != frames[0].height)
            throw std::invalid_argument("GIF frames must have the same size");
        if (i > 0 && !out->open("frames.gif", specs[i], OIIO::ImageOutput::AppendSubimage))
            throw std::runtime_error("cannot encode GIF frame: " + out->geterror());
        std::vector<std::uint8_t> scratch;
        const auto& rgba = colour8(frames[i], exposure, scratch);
        if (!out->write_image(OIIO::TypeDesc::UINT8, rgba.data()))
            throw std::runtime_error("cannot encode GIF frame: " + out->geterror());
    }
    if (!out->close()) throw std::runtime_error("cannot encode GIF: " + out->geterror());
    return bytes;
}

const char* format_name(Format f) {
    switch (f) {
        case Format::Png: return "png";
        case Format::Jpeg: return "jpeg";
        case Format::Webp: return "webp";
        case Format::Exr: return "exr";
        case Format::Gif: return "gif";
    }
    return "?";
}

std::vector<unsigned char> encode(Format format, const std::vector<render::RenderedImage>& frames, const EncodeOptions& o) {
    if (frames.empty()) throw std::invalid_argument("no frame to encode");
    switch (format) {
        case Format::Png: return encode_png(frames.front(), o.exposure);
        case Format::Jpeg: return encode_jpeg(frames.front(), o.exposure, o.quality);
        case Format::Webp: return encode_webp(frames.front(), o.exposure, o.quality);
        case Format::Exr: return encode_exr(frames.front(), o.exr_compression);
        case Format::Gif: return encode_gif(frames, o.exposure, o.fps);
    }
    throw std::invalid_argument("unknown format");
}

texture::BarkLibrary load_bark_library(const std::filesystem::path& dir, const std::filesystem::path& cache_dir,
                                       std::uint64_t cache_bytes, const std::vector<texture::WangParams>& configs) {
    if (configs.empty()) throw std::invalid_argument("load_bark_library: no tile configuration");
    texture::BarkLibrary lib;
    for (const auto& p : configs) {
        texture::BarkConfig c;
        c.params = p;
        lib.configs.push_back(std::move(c));
    }
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error(dir.string() + ": bark folder does not exist");
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.is_regular_file() && !e.path().filename().string().starts_with(".")) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    texture::TileCache cache(cache_dir, cache_bytes);
    int largest_tile = 0;
    for (const auto& p : configs) largest_tile = std::max(largest_tile, p.tile_size);
    for (const auto& f : files) {
        auto in = OIIO::ImageInput::open(f.string());
        if (!in) throw std::runtime_error(f.string() + ": cannot be read as an image: " + OIIO::geterror());
        const auto& spec = in->spec();
        std::vector<float> px(std::size_t(spec.width) * spec.height * 3);
        // Read RGB as float; OpenImageIO linearises nothing, so 8-bit files are taken as sRGB.
        if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data()))
            throw std::runtime_error(f.string() + ": " + in->geterror());
        const bool srgb = spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16;
        texture::Image img(spec.width, spec.height);
        for (std::size_t i = 0; i < img.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = px[3 * i + std::size_t(c)];
                img.pixels[i][c] = srgb ? texture::srgb_to_linear(v) : v;
            }
        if (img.width < largest_tile || img.height < largest_tile)
            throw std::runtime_error(f.string() + ": a bark exemplar must be at least " + std::to_string(largest_tile) +
                                     " pixels a side");
        lib.names.push_back(f.stem().string());
        for (auto& c : lib.configs) {
            cache.append(c, img);
            lib.content_hash = lib.content_hash * 0x100000001b3ull ^ texture::TileCache::key(img, c.params);
        }
    }
    if (lib.names.empty()) throw std::runtime_error(dir.string() + ": no bark exemplars");
    return lib;
}

model::Foliage load_foliage(const std::filesystem::path& dir) {
    model::Foliage f;
    f.cloud = model::LeafCloud::load(dir / "leafcloud.gltf");
    // leaf.png, then every other PNG of the folder by name: one layer each.
    std::vector<std::filesystem::path> files{dir / "leaf.png"};
    std::vector<std::filesystem::path> more;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
        if (entry.is_regular_file() && entry.path().extension() == ".png" && entry.path().filename() != "leaf.png") more.push_back(entry.path());
    std::sort(more.begin(), more.end());
    files.insert(files.end(), more.begin(), more.end());
    if (files.size() > 64) throw std::runtime_error(dir.string() + ": at most 64 leaf textures");
    for (const auto& path : files) {
        const auto file = path.string();
        // Straight alpha, as written: no premultiplication on the way in.
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);
        auto in = OIIO::ImageInput::open(file, &config);
        if (!in) throw std::runtime_error(file + ": cannot be read as an image: " + OIIO::geterror());
        const auto& spec = in->spec();
        if (spec.width != spec.height || spec.width < 4 || spec.width > 2048 || spec.nchannels != 4)
            throw std::runtime_error(file + ": a leaf texture must be square RGBA, 4 to 2048 pixels a side");
        if (f.texture_size == 0) f.texture_size = static_cast<std::uint32_t>(spec.width);
        if (static_cast<std::uint32_t>(spec.width) != f.texture_size)
            throw std::runtime_error(file + ": every leaf texture must be " + std::to_string(f.texture_size) + " pixels a side, like leaf.png");
        const std::size_t at = f.texture_rgba8.size();
        f.texture_rgba8.resize(at + std::size_t(spec.width) * std::size_t(spec.height) * 4);
        if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, f.texture_rgba8.data() + at)) throw std::runtime_error(file + ": " + in->geterror());
        f.leaf_names.push_back(path.stem().string());
    }
    return f;
}

std::vector<texture::WangParams> shipped_bark_configs() {
    std::vector<texture::WangParams> out;
    for (int size : texture::kBarkTileSizes)
        for (int colours : texture::kBarkEdgeColours) {
            texture::WangParams p;
            p.tile_size = size;
            p.colours = colours;
            out.push_back(p);
        }
    return out;
}

}  // namespace sylva::image
