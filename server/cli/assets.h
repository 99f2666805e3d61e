#pragma once
// The asset folder a run uses: --assets, else $SYLVA_ASSETS, else the build's default.
#include <filesystem>
#include <string>

#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"

namespace sylva::app {

std::filesystem::path resolve_assets_dir(const std::string& flag);

struct Assets {
    model::ElementSet elements;
    model::SpeciesLibrary species;
    // The asset set's identity (element files and species files together).
    std::uint64_t hash() const;
};

// Loads elements/ and species/ from the folder; throws model::AssetError.
Assets load_assets(const std::filesystem::path& dir);

}  // namespace sylva::app
