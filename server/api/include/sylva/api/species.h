#pragma once
// The species catalogue: every species of the asset set as GET /v1/species and
// `sylva species --json` answer it (names, crown, reference sizes with their source, the
// heights a scene draws by default and the ages that grow them).
#include <nlohmann/json.hpp>

#include "sylva/model/rule_set.h"

namespace sylva::api {

// "broad" or "conical".
const char* crown_name(model::CrownClass c);
// One species: name, common_name, latin, crown ("broad" or "conical"), description, leaf,
// bark, deciduous, reference {height_m, crown_width_m, crown_base_m, dbh_m, leaf_area_index,
// source}, default_height_m (the range a scene draws without `height` or `age`) and
// default_age_years (the ages its growth curve gives for those heights).
nlohmann::json species_entry(const model::RuleSet& rules);
// Every species, in the library's order (by name).
nlohmann::json species_catalogue(const model::SpeciesLibrary& species);

}  // namespace sylva::api
