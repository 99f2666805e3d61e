// A LiDAR scan's files and its tar (see scan_files.h).
#include "sylva/image/scan_files.h"

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "sylva/frame/ground_truth.h"
#include "sylva/image/bundle.h"
#include "sylva/lidar/point_files.h"

#ifndef SYLVA_VERSION
#define SYLVA_VERSION "0"
#endif

namespace sylva::image {

std::string scan_truth_json(const frame::SceneResult& r, const scene::SceneSpec& spec, const model::ElementSet& elements,
                            const model::SpeciesLibrary& species) {
    using nlohmann::json;
    const lidar::ScanStats& st = r.scan->stats;
    json j;
    j["axes"] = "x east, y north (the scene's -z), z up, metres (the LAS and PLY files' axes; positions below too)";
    j["scanner"] = std::string(scene::name_of(spec.lidar->scanner));
    j["pulses"] = st.pulses;
    j["sub_rays_per_pulse"] = st.sub_rays;
    j["points"] = st.points;
    j["pulses_with_ground_return"] = st.ground_pulses;
    j["beam_share_on_ground"] = st.ground_energy;
    j["geometry"] = {{"wood_triangles", st.geometry.wood_triangles},
                     {"leaf_clouds", st.geometry.clouds},
                     {"leaf_cloud_triangles", st.geometry.cloud_triangles},
                     {"ground_triangles", st.geometry.ground_triangles}};
    j["timings_ms"] = {{"skin", st.geometry.skin_ms}, {"build", st.geometry.build_ms}, {"cast", st.cast_ms}, {"scan", r.scan_ms}};
    json names = json::array();
    for (const auto& s : species.species()) names.push_back(s.name);
    j["species"] = names;
    j["classes"] = {{"1", "ground"}, {"2", "trunk"}, {"3", "branch"}, {"4", "foliage"}};
    const auto dims = frame::measure_forest(*r.forest, elements, species, r.cloud_radius);
    json trees = json::array();
    for (std::size_t t = 0; t < r.forest->placements.size(); ++t) {
        const glm::vec3 p = r.forest->placements[t].position;
        trees.push_back(frame::tree_truth(*r.forest, t, species, &dims[t], {p.x, -p.z, p.y}));
    }
    j["trees"] = std::move(trees);
    return j.dump(1);
}

std::vector<unsigned char> encode_scan(scene::OutputFormat format, const frame::SceneResult& r, const scene::SceneSpec& spec,
                                       const model::ElementSet& elements, const model::SpeciesLibrary& species) {
    if (!r.scan) throw std::invalid_argument("no scan to encode");
    switch (format) {
        case scene::OutputFormat::Las: return lidar::write_las(*r.scan, std::string("Sylva ") + SYLVA_VERSION);
        case scene::OutputFormat::Ply: return lidar::write_ply(*r.scan);
        case scene::OutputFormat::Tar: {
            std::vector<unsigned char> out;
            const auto las = lidar::write_las(*r.scan, std::string("Sylva ") + SYLVA_VERSION);
            append_tar_member(out, "000000.las", las.data(), las.size());
            const std::string truth = scan_truth_json(r, spec, elements, species);
            append_tar_member(out, "000000.json", reinterpret_cast<const unsigned char*>(truth.data()), truth.size());
            if (r.rasters) {
                const std::pair<const char*, const lidar::Raster*> rasters[] = {
                    {"chm", &r.rasters->chm}, {"dsm", &r.rasters->dsm}, {"dtm", &r.rasters->dtm}};
                for (const auto& [name, raster] : rasters) {
                    const auto tif = lidar::write_geotiff(*raster, std::string("Sylva ") + name + ", metres");
                    append_tar_member(out, std::string("000000.") + name + ".tif", tif.data(), tif.size());
                }
            }
            append_tar_end(out);
            return out;
        }
        default: break;
    }
    throw std::invalid_argument("a scan is delivered as las, ply or tar");
}

}  // namespace sylva::image
