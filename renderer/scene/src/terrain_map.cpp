// Height maps: decoding a map file's bytes with OpenImageIO, and the maps of the asset set
// by name (see scene.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "sylva/model/error.h"
#include "sylva/scene/scene.h"

namespace sylva::scene {

namespace {

// The file kind from its first bytes (OpenImageIO picks its reader by the name).
const char* name_for(std::string_view b) {
    if (b.size() >= 8 && b.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return "map.png";
    if (b.size() >= 4 && b.substr(0, 4) == std::string_view("\x76\x2f\x31\x01", 4)) return "map.exr";
    if (b.size() >= 4 && (b.substr(0, 4) == std::string_view("II*\0", 4) || b.substr(0, 4) == std::string_view("MM\0*", 4)))
        return "map.tif";
    return nullptr;
}

struct Registry {
    std::mutex mutex;
    std::filesystem::path dir;
    std::map<std::string, std::shared_ptr<const model::Terrain>> maps;  // by name + cell + range
};
Registry& registry() {
    static Registry r;
    return r;
}

}  // namespace

std::string base64_decode(std::string_view in, const std::string& field) {
    static const std::array<int, 256> table = [] {
        std::array<int, 256> t{};
        t.fill(-1);
        const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(a[i])] = i;
        return t;
    }();
    std::string out;
    out.reserve(in.size() / 4 * 3 + 3);
    std::uint32_t acc = 0;
    int bits = 0;
    std::size_t i = 0;
    for (; i < in.size() && in[i] != '='; ++i) {
        const int v = table[static_cast<unsigned char>(in[i])];
        if (v < 0) throw SceneError(field, "is not base64: byte " + std::to_string(i) + " is outside the standard alphabet");
        acc = (acc << 6) | std::uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<char>((acc >> bits) & 0xffu));
        }
    }
    for (; i < in.size(); ++i)
        if (in[i] != '=') throw SceneError(field, "is not base64: data after its padding at byte " + std::to_string(i));
    return out;
}

std::shared_ptr<const model::Terrain> decode_height_map(std::string_view bytes, float cell_m, const glm::vec2* range,
                                                        const std::string& field) {
    const char* name = name_for(bytes);
    if (!name) throw SceneError(field, "is not a PNG, TIFF or EXR file (its first bytes are none of theirs)");
    OIIO::Filesystem::IOMemReader reader(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open(name, nullptr, &reader);
    if (!in) throw SceneError(field, std::string("cannot be read: ") + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    const auto w = static_cast<std::uint32_t>(std::max(spec.width, 0)), h = static_cast<std::uint32_t>(std::max(spec.height, 0));
    if (w < 2 || h < 2 || w > model::Terrain::kMaxSamples || h > model::Terrain::kMaxSamples)
        throw SceneError(field, "is " + std::to_string(w) + " x " + std::to_string(h) + " samples; a height map has 2 to " +
                                    std::to_string(model::Terrain::kMaxSamples) + " a side");
    const bool integer = !spec.format.is_floating_point();
    if (integer && !range)
        throw SceneError(field, "is an integer image: give height_range_m, the heights of its black and white in metres");
    std::vector<float> samples(std::size_t(w) * h);
    // The first channel, as float (an integer format's 0 … 1).
    if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, samples.data())) throw SceneError(field, "cannot be decoded: " + in->geterror());
    if (range)
        for (float& v : samples) v = range->x + v * (range->y - range->x);
    try {
        const glm::vec2 origin(-0.5f * cell_m * float(w - 1), -0.5f * cell_m * float(h - 1));
        return std::make_shared<const model::Terrain>(w, h, cell_m, origin, std::move(samples));
    } catch (const model::ModelError& e) {
        throw SceneError(field, e.what());
    }
}

void set_height_map_dir(const std::filesystem::path& dir) {
    Registry& r = registry();
    const std::lock_guard lock(r.mutex);
    r.dir = dir;
    r.maps.clear();
}

std::shared_ptr<const model::Terrain> height_map_asset(const std::string& name, float cell_m, const glm::vec2* range,
                                                       const std::string& field) {
    Registry& r = registry();
    std::filesystem::path dir;
    const std::string key =
        name + "|" + std::to_string(cell_m) + "|" + (range ? std::to_string(range->x) + "," + std::to_string(range->y) : "");
    {
        const std::lock_guard lock(r.mutex);
        if (const auto it = r.maps.find(key); it != r.maps.end()) return it->second;
        dir = r.dir;
    }
    std::vector<std::string> known;
    std::error_code ec;
    if (!dir.empty())
        for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
            const std::string ext = e.path().extension().string();
            if (ext != ".png" && ext != ".tif" && ext != ".tiff" && ext != ".exr") continue;
            if (e.path().stem() == name) {
                std::ifstream f(e.path(), std::ios::binary);
                const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
                auto map = decode_height_map(bytes, cell_m, range, field);
                const std::lock_guard lock(r.mutex);
                return r.maps.emplace(key, std::move(map)).first->second;
            }
            known.push_back(e.path().stem().string());
        }
    std::sort(known.begin(), known.end());
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw SceneError(
        field, "no height map '" + name + "' in the asset set (" + (list.empty() ? std::string("it has none") : "known: " + list) + ")");
}

}  // namespace sylva::scene
