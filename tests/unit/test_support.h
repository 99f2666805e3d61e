#pragma once
#include <filesystem>
#include <string>

#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"

namespace sylva::test {

inline std::filesystem::path assets_dir() { return SYLVA_TEST_ASSETS; }

// The shipped element set and species, loaded once.
const model::ElementSet& default_elements();
const model::SpeciesLibrary& default_species();

// A fresh, empty temporary folder, removed when the object dies.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace sylva::test
