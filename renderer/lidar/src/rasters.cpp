// Canopy rasters from vertical rays, and float GeoTIFF through libtiff and libgeotiff (see
// point_files.h).
#include <geotiff.h>
#include <geovalues.h>
#include <unistd.h>
#include <xtiffio.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "sylva/lidar/point_files.h"

namespace sylva::lidar {

CanopyRasters canopy_rasters(const ScanGeometry& geometry, const model::Terrain& terrain, glm::vec2 area_min, glm::vec2 area_max,
                             float cell_m) {
    CanopyRasters out;
    const glm::vec2 size = area_max - area_min;
    const auto w = static_cast<std::uint32_t>(std::ceil(size.x / cell_m - 1e-4f));
    const auto h = static_cast<std::uint32_t>(std::ceil(size.y / cell_m - 1e-4f));
    if (w == 0 || h == 0 || w > kMaxRasterSide || h > kMaxRasterSide)
        throw std::length_error("a raster of " + std::to_string(w) + " × " + std::to_string(h) + " cells; at most " +
                                std::to_string(kMaxRasterSide) + " a side");
    for (Raster* r : {&out.dsm, &out.dtm, &out.chm}) {
        r->width = w;
        r->height = h;
        r->cell_m = cell_m;
        r->origin = area_min;
        r->values.assign(std::size_t(w) * h, 0.0f);
    }
    const glm::vec2 range = terrain.range(area_min, area_max);
    const float top = range.y + 1000.0f;
    const auto rows = static_cast<std::int64_t>(h);
#pragma omp parallel for schedule(dynamic, 4)
    for (std::int64_t ri = 0; ri < rows; ++ri) {
        const auto row = std::uint32_t(ri);
        for (std::uint32_t col = 0; col < w; ++col) {
            const glm::vec2 c = area_min + (glm::vec2(float(col), float(row)) + 0.5f) * cell_m;
            const float ground = terrain.height(c.x, c.y);
            float highest = ground;
            for (int s = 0; s < 4; ++s) {  // a 2 × 2 grid of rays in the cell
                const glm::vec2 at = c + (glm::vec2(float(s & 1), float(s >> 1)) - 0.5f) * 0.5f * cell_m;
                Surface hit;
                if (geometry.intersect({at.x, top, at.y}, {0.0f, -1.0f, 0.0f}, 1e6f, hit)) highest = std::max(highest, top - hit.t);
            }
            const std::size_t i = std::size_t(row) * w + col;
            out.dsm.values[i] = highest;
            out.dtm.values[i] = ground;
            out.chm.values[i] = std::max(0.0f, highest - ground);
        }
    }
    return out;
}

std::vector<unsigned char> write_geotiff(const Raster& raster, const std::string& description) {
    static std::atomic<unsigned> serial{0};
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("sylva-raster-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".tif");
    struct Remove {
        const std::filesystem::path& f;
        ~Remove() {
            std::error_code ec;
            std::filesystem::remove(f, ec);
        }
    } remove{file};
    TIFF* tif = XTIFFOpen(file.c_str(), "w");
    if (!tif) throw std::runtime_error("cannot write a GeoTIFF at " + file.string());
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, raster.width);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, raster.height);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 32);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
    TIFFSetField(tif, TIFFTAG_PREDICTOR, PREDICTOR_FLOATINGPOINT);
    TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 16);
    TIFFSetField(tif, TIFFTAG_SOFTWARE, "Sylva");
    TIFFSetField(tif, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
    // The west–north corner: column 0 at the least x, row 0 at the least z (the greatest
    // northing, y = −z).
    double tie[6] = {0.0, 0.0, 0.0, raster.origin.x, -raster.origin.y, 0.0};
    double scale[3] = {raster.cell_m, raster.cell_m, 0.0};
    TIFFSetField(tif, TIFFTAG_GEOTIEPOINTS, 6, tie);
    TIFFSetField(tif, TIFFTAG_GEOPIXELSCALE, 3, scale);
    GTIF* gt = GTIFNew(tif);
    if (!gt) {
        XTIFFClose(tif);
        throw std::runtime_error("libgeotiff: no GeoTIFF directory");
    }
    GTIFKeySet(gt, GTModelTypeGeoKey, TYPE_SHORT, 1, ModelTypeProjected);
    GTIFKeySet(gt, GTRasterTypeGeoKey, TYPE_SHORT, 1, RasterPixelIsArea);
    GTIFKeySet(gt, GTCitationGeoKey, TYPE_ASCII, 0, "Sylva scene metres: x east, y north (scene -z), origin the scene origin");
    GTIFKeySet(gt, ProjectedCSTypeGeoKey, TYPE_SHORT, 1, KvUserDefined);
    GTIFKeySet(gt, ProjLinearUnitsGeoKey, TYPE_SHORT, 1, Linear_Meter);
    GTIFKeySet(gt, VerticalUnitsGeoKey, TYPE_SHORT, 1, Linear_Meter);
    GTIFWriteKeys(gt);
    GTIFFree(gt);
    std::vector<float> row(raster.width);
    bool ok = true;
    for (std::uint32_t r = 0; r < raster.height && ok; ++r) {
        std::copy_n(raster.values.begin() + std::ptrdiff_t(std::size_t(r) * raster.width), raster.width, row.begin());
        ok = TIFFWriteScanline(tif, row.data(), r, 0) == 1;
    }
    XTIFFClose(tif);
    if (!ok) throw std::runtime_error("libtiff: writing " + file.string() + " failed");
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace sylva::lidar
