#pragma once
// Species rule sets (method §2): which element, leaf cloud or nothing attaches to each leaf
// face (Choice, FaceRule), the species that hold them (RuleSet) and their library.
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/element_set.h"
#include "sylva/model/leaf_cloud.h"

namespace sylva::model {

// Hard limits, documented in the README. A species may ask for less, never for more.
inline constexpr int kMaxElementsPerTree = 20000;
inline constexpr int kMaxTreeDepth = 64;

struct Range {
    float min = 1.0f;
    float max = 1.0f;
};

struct Choice {
    enum class Kind : std::uint8_t { Element, Foliage, Nothing };
    Kind kind = Kind::Nothing;
    int element = -1;  // ElementSet index, for Kind::Element
    float weight = 1.0f;
    Range length;                   // stretch along the growth axis (stretchable elements only)
    std::uint8_t rotations = 0x3f;  // bit k set: k·60° allowed
    int min_depth = 0;
    int max_depth = INT_MAX;
    int min_order = 0;
    int max_order = INT_MAX;

    bool allowed(int depth, int order) const {
        return depth >= min_depth && depth <= max_depth && order >= min_order && order <= max_order;
    }
};

struct FaceRule {
    std::vector<Choice> choices;  // empty: nothing grows here
};

// What a species looks like from outside, for the tests of its form (crown profile).
enum class CrownClass : std::uint8_t { Conical, Broad };

// Published reference sizes of a mature stand-grown tree of the species (docs/species.md):
// what the grown trees are measured against.
struct SpeciesReference {
    Range height_m{0.0f, 0.0f};
    Range crown_width_m{0.0f, 0.0f};
    Range crown_base_m{0.0f, 0.0f};  // height of the lowest live foliage
    Range dbh_m{0.0f, 0.0f};         // trunk diameter at 1.3 m
    std::string source;
    // One-sided leaf area per ground area of a closed stand ({0, 0}: none given), and its source.
    Range leaf_area_index{0.0f, 0.0f};
    std::string leaf_area_index_source;
};

// Height over age (Chapman–Richards): H(a) = max_height · (1 − e^(−rate·a))^shape.
struct GrowthCurve {
    float max_height_m = 30.0f;
    float rate = 0.03f;
    float shape = 1.5f;
    float height_at(float age_years) const;
    float age_at(float height_m) const;  // inverse; +inf at or above max_height
};

// The season a forest is seen in: which leaf colour its species wear, and whether the
// deciduous ones are leaf-off (winter).
enum class Season : std::uint8_t { Spring, Summer, Autumn, Winter };

// One species: which element, leaf cloud or nothing attaches to each leaf face, with what
// probability, stretch and k·60° rotation, within which depth and branch order, and a
// tropism that biases the rotation choice. Data files in assets/species/, format in
// docs/species-format.md.
struct RuleSet {
    std::string name;
    std::string description;
    std::string common_name;  // "Norway spruce"
    std::string latin;        // "Picea abies"
    CrownClass crown_class = CrownClass::Broad;
    SpeciesReference reference;
    GrowthCurve growth;
    int trunk_element = -1;  // the root element of every tree of this species
    Range trunk_length;      // its stretch
    Range trunk_radius_m;    // world size of the root face's circumradius, metres
    int seal_element = -1;   // closes every leaf face where nothing more grows
    int max_depth = 16;
    int max_elements = 4000;
    glm::vec3 tropism_direction{0.0f, 1.0f, 0.0f};
    float tropism_strength = 0.0f;
    float foliage_size = 1.0f;  // leaf-cloud size in root-face radii of the trunk
    int foliage_min_order = 1;  // element anchors carry leaves from this branch order
    float foliage_anchor_probability = 0.0f;
    // A terminal shoot (a face sealed because growth stopped: the element or depth limit, or no
    // choice allowed there) carries leaves from foliage_min_order on; true with a foliage block.
    bool foliage_terminal = false;
    // m² of one-sided leaf in a cloud of size 1 m wearing this species' leaf texture
    // (Foliage::unit_leaf_area_of(leaf)); set when the foliage is loaded, 0 before.
    float unit_leaf_area = 0.0f;
    float rest_bend_deg = 6.0f;                      // rest-pose bend per joint, up to this (and the joint's limit)
    float rest_twist_deg = 20.0f;                    // rest-pose twist about the joint's axis, ± this
    float droop_deg = 0.0f;                          // rest-pose bend of side-branch joints toward the ground, up to this
    std::string leaf = "leaf";                       // leaf texture of the clouds (assets/foliage/NAME.png)
    glm::vec3 bark_colour{0.35f, 0.27f, 0.2f};       // linear RGB; tints the bark exemplar
    std::string bark_exemplar = "furrowed";          // name of a bark exemplar (assets/bark/NAME.*)
    glm::vec3 leaf_colour{0.2f, 0.4f, 0.1f};         // linear RGB, summer
    glm::vec3 spring_leaf_colour{0.2f, 0.4f, 0.1f};  // linear RGB, spring's fresh leaves (default: leaf_colour)
    glm::vec3 autumn_leaf_colour{0.2f, 0.4f, 0.1f};  // linear RGB, autumn (default: leaf_colour)
    bool deciduous = false;                          // sheds its foliage: leaf-off in winter
    bool needle_litter = false;                      // what it drops on the forest floor: needles, else leaves
    // The leaf colour in a season: spring's, the summer leaf_colour, autumn's; in winter an
    // evergreen keeps its autumn colour (a deciduous species has no leaves then).
    glm::vec3 leaf_colour_in(Season season) const {
        return season == Season::Spring ? spring_leaf_colour : season == Season::Summer ? leaf_colour : autumn_leaf_colour;
    }
    // A deciduous species in winter: its trees grow no leaf clouds, the bare crown shows its branching.
    bool leaf_off(Season season) const { return deciduous && season == Season::Winter; }
    // rules[element][leaf face]; an element without rules grows nothing.
    std::vector<std::vector<FaceRule>> rules;

    // Parses and validates one rule set against the element set. Throws AssetError naming
    // `origin`, the JSON path of the offending field and what is allowed.
    static RuleSet parse(std::string_view json_text, std::string_view origin, const ElementSet& elements);
    static RuleSet load(const std::filesystem::path& file, const ElementSet& elements);
};

// Every `*.json` in a folder, sorted by species name.
class SpeciesLibrary {
public:
    static SpeciesLibrary load(const std::filesystem::path& dir, const ElementSet& elements);
    const std::vector<RuleSet>& species() const { return species_; }
    int find(std::string_view name) const;  // -1 if absent
    std::vector<std::string> names() const;
    std::uint64_t content_hash() const { return content_hash_; }
    // Each species' unit_leaf_area from the loaded foliage (its leaf texture's layer).
    void set_leaf_areas(const Foliage& foliage);

private:
    std::vector<RuleSet> species_;
    std::uint64_t content_hash_ = 0;
};

}  // namespace sylva::model
