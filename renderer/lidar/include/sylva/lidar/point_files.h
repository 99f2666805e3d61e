#pragma once
// A scan's files: LAS 1.4 (ASPRS R15: point data record format 6 with the Extra Bytes VLR
// for each point's truth), binary PLY, and its canopy rasters as float GeoTIFF (libgeotiff).
// Axes in every file: x east, y north (Sylva's −z), z up, metres.
#include <cstdint>
#include <string>
#include <vector>

#include "sylva/lidar/scan.h"

namespace sylva::lidar {

// Point data record format 6 (30 bytes) and the extra bytes, in this order: tree_id
// (uint32, tree index + 1), species (uint16, species index + 1), sylva_class (uint8: 1
// ground, 2 trunk, 3 branch, 4 foliage), normal_x, normal_y, normal_z (float32).
inline constexpr std::uint16_t kLasRecordBytes = 30 + 4 + 2 + 1 + 12;
inline constexpr double kLasScale = 0.001;  // millimetres

// `software` goes into the header's generating software. `day`/`year`: the creation date
// (fixed by the caller, so the bytes are a function of the scene).
std::vector<unsigned char> write_las(const Scan& scan, const std::string& software, std::uint16_t day = 1, std::uint16_t year = 2026);
// binary_little_endian PLY, one vertex a return: float x y z nx ny nz, uchar red green blue
// (a colour by tree id; ground grey), ushort intensity, uchar return_number,
// number_of_returns, classification, uint tree_id, ushort species, uchar sylva_class, double
// gps_time.
std::vector<unsigned char> write_ply(const Scan& scan);

// A raster over the xz rectangle [origin, origin + (width, height)·cell]: row 0 the
// northernmost (least z), column 0 the westernmost.
struct Raster {
    std::uint32_t width = 0, height = 0;
    float cell_m = 0.5f;
    glm::vec2 origin{0.0f};  // xz of the raster's west–north corner (least x, least z)
    std::vector<float> values;
    float at(std::uint32_t col, std::uint32_t row) const { return values[std::size_t(row) * width + col]; }
};

// The canopy models over a rectangle: the surface model (DSM: the highest first surface in
// each cell, of four vertical rays in it), the terrain model (DTM: the ground's height at
// the cell's centre) and the canopy height model (CHM = DSM − DTM, 0 on open ground).
struct CanopyRasters {
    Raster dsm, dtm, chm;
};
CanopyRasters canopy_rasters(const ScanGeometry& geometry, const model::Terrain& terrain, glm::vec2 area_min, glm::vec2 area_max,
                             float cell_m);
// Limits: a raster's side.
inline constexpr std::uint32_t kMaxRasterSide = 8192;

// A float32 GeoTIFF: ModelPixelScale and ModelTiepoint place its west–north corner at
// (x, −z) of a local projected system in metres (GeoKeys: user-defined projection, linear
// unit metre, PixelIsArea, a citation naming the axes). Deflate-compressed.
std::vector<unsigned char> write_geotiff(const Raster& raster, const std::string& description);

}  // namespace sylva::lidar
