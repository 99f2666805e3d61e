// sylva-barkgen OUT_DIR            writes every procedural bark exemplar as KIND.png (256², sRGB):
//                                  furrowed, plated, birch, smooth, scaly and fissured
//                                  (texture::bark_exemplar_kinds())
// sylva-barkgen --atlas KIND FILE  writes an atlas of KIND's Wang tiles (rows: type × colours)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <OpenImageIO/imageio.h>

#include "sylva/texture/colour.h"
#include "sylva/texture/wang_tiles.h"

namespace {

bool write(const std::string& file, const sylva::texture::Image& img) {
    std::vector<unsigned char> px(std::size_t(img.width) * std::size_t(img.height) * 3);
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) px[3 * i + std::size_t(c)] = sylva::texture::linear_to_srgb8(img.pixels[i][c]);
    auto out = OIIO::ImageOutput::create(file);
    if (!out) return false;
    OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT8);
    return out->open(file, spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close();
}

}  // namespace

int main(int argc, char** argv) {
    using namespace sylva::texture;
    if (argc == 4 && std::string(argv[1]) == "--atlas") {
        const Image ex = make_bark_exemplar(argv[2], 256, 1);
        WangParams p;
        const WangTileSet set = synthesize_wang_tiles(ex, p);
        const int T = p.tile_size, per_row = p.colours * p.colours * p.colours * p.colours * p.variants;
        const int rows = static_cast<int>(set.tiles.size()) / per_row;
        Image atlas(per_row * (T + 2), rows * (T + 2));
        for (std::size_t i = 0; i < set.tiles.size(); ++i) {
            const int cx = static_cast<int>(i) % per_row, cy = static_cast<int>(i) / per_row;
            for (int y = 0; y < T; ++y)
                for (int x = 0; x < T; ++x) atlas.at(cx * (T + 2) + x, cy * (T + 2) + y) = set.tiles[i].image.at(x, y);
        }
        return write(argv[3], atlas) ? 0 : 1;
    }
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR | --atlas KIND FILE\n", argv[0]);
        return 2;
    }
    for (const std::string& kind : bark_exemplar_kinds())
        if (!write(std::string(argv[1]) + "/" + kind + ".png", make_bark_exemplar(kind, 256, 1))) return 1;
    return 0;
}
