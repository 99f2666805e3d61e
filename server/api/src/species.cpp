// The species catalogue (see species.h).
#include "sylva/api/species.h"

#include <cmath>

#include "sylva/scene/forest_builder.h"

namespace sylva::api {

namespace {

nlohmann::json range_json(const model::Range& r) { return nlohmann::json::array({r.min, r.max}); }

// A growth curve's age for a height, rounded to a year; null where the curve never reaches it.
nlohmann::json age_json(const model::GrowthCurve& g, float height_m) {
    const float a = g.age_at(height_m);
    return std::isfinite(a) ? nlohmann::json(std::round(a)) : nlohmann::json(nullptr);
}

}  // namespace

const char* crown_name(model::CrownClass c) { return c == model::CrownClass::Conical ? "conical" : "broad"; }

nlohmann::json species_entry(const model::RuleSet& s) {
    const model::Range heights = scene::default_height_range(s);
    nlohmann::json reference = {{"height_m", range_json(s.reference.height_m)},
                                {"crown_width_m", range_json(s.reference.crown_width_m)},
                                {"crown_base_m", range_json(s.reference.crown_base_m)},
                                {"dbh_m", range_json(s.reference.dbh_m)},
                                {"source", s.reference.source}};
    if (s.reference.leaf_area_index.max > 0.0f) reference["leaf_area_index"] = range_json(s.reference.leaf_area_index);
    return {{"name", s.name},
            {"common_name", s.common_name},
            {"latin", s.latin},
            {"crown", crown_name(s.crown_class)},
            {"description", s.description},
            {"leaf", s.leaf},
            {"bark", s.bark_exemplar},
            {"deciduous", s.deciduous},
            {"reference", std::move(reference)},
            {"default_height_m", range_json(heights)},
            {"default_age_years", nlohmann::json::array({age_json(s.growth, heights.min), age_json(s.growth, heights.max)})}};
}

nlohmann::json species_catalogue(const model::SpeciesLibrary& species) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& s : species.species()) out.push_back(species_entry(s));
    return out;
}

}  // namespace sylva::api
