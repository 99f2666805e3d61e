#pragma once
// A LiDAR scan's delivery (scene lidar): the LAS 1.4 file, the PLY file, or the tar — one
// WebDataset sample, key 000000 — of 000000.las, 000000.json (the scan's figures and every
// tree's truth: id, species, position, height, dbh, crown, as the image bundle's metadata
// measures them) and the canopy rasters 000000.chm.tif, .dsm.tif and .dtm.tif (float GeoTIFF).
#include <vector>

#include "sylva/frame/scene_plan.h"
#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"
#include "sylva/scene/scene.h"

namespace sylva::image {

// The scan's file for `format` (las, ply or tar). Throws std::invalid_argument for another
// format or a result without a scan.
std::vector<unsigned char> encode_scan(scene::OutputFormat format, const frame::SceneResult& result, const scene::SceneSpec& spec,
                                       const model::ElementSet& elements, const model::SpeciesLibrary& species);

// The tar's 000000.json: the scan's figures and every tree's truth.
std::string scan_truth_json(const frame::SceneResult& result, const scene::SceneSpec& spec, const model::ElementSet& elements,
                            const model::SpeciesLibrary& species);

}  // namespace sylva::image
