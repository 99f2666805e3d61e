// Rule sets and species: loading, validation, choices by weight (see rule_set.h).
#include "sylva/model/rule_set.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <xxhash.h>

#include "json_reader.h"
#include "sylva/model/error.h"

namespace sylva::model {

using detail::JsonField;
using detail::read_file;

namespace {

Range read_range(const JsonField& f, float lo, float hi) {
    const auto a = f.array(2, 2);
    Range r{a[0].real(lo, hi), a[1].real(lo, hi)};
    if (r.min > r.max) f.fail("must be [min, max] with min <= max");
    return r;
}

int element_by_name(const JsonField& f, const ElementSet& elements) {
    const std::string name = f.string();
    const int i = elements.find(name);
    if (i < 0) {
        std::string list;
        for (const auto& e : elements.elements()) list += (list.empty() ? "" : ", ") + e.name;
        f.fail("names element '" + name + "', which is not in the element set (" + list + ")");
    }
    return i;
}

Choice read_choice(const JsonField& c, const ElementSet& elements) {
    c.allow_only({"kind", "element", "weight", "length", "rotations", "min_depth", "max_depth", "min_order", "max_order"});
    Choice ch;
    const std::string kind = c["kind"].string();
    if (kind == "element") ch.kind = Choice::Kind::Element;
    else if (kind == "foliage") ch.kind = Choice::Kind::Foliage;
    else if (kind == "nothing") ch.kind = Choice::Kind::Nothing;
    else c["kind"].fail("must be \"element\", \"foliage\" or \"nothing\", got \"" + kind + "\"");
    ch.weight = c["weight"].real(0.0f, 1000.0f);
    if (ch.kind == Choice::Kind::Element) {
        ch.element = element_by_name(c["element"], elements);
        if (c.has("length")) ch.length = read_range(c["length"], 0.25f, 4.0f);
        const Element& e = elements[static_cast<std::size_t>(ch.element)];
        if ((ch.length.min != 1.0f || ch.length.max != 1.0f) && !e.stretchable)
            c["length"].fail("element '" + e.name +
                             "' cannot be stretched (its leaf faces are not perpendicular to its "
                             "growth axis, a stretch would make them irregular): length must be "
                             "[1, 1]");
        if (c.has("rotations")) {
            ch.rotations = 0;
            for (const auto& r : c["rotations"].array(1, 6)) {
                const auto k = r.integer(0, 5);
                if (ch.rotations & (1u << k)) r.fail("rotation " + std::to_string(k) + " repeats");
                ch.rotations = static_cast<std::uint8_t>(ch.rotations | (1u << k));
            }
        }
    } else {
        for (const char* key : {"element", "length", "rotations"})
            if (c.has(key)) c[key].fail("only applies to kind \"element\"");
    }
    if (c.has("min_depth")) ch.min_depth = static_cast<int>(c["min_depth"].integer(0, kMaxTreeDepth));
    if (c.has("max_depth")) ch.max_depth = static_cast<int>(c["max_depth"].integer(0, kMaxTreeDepth));
    if (ch.min_depth > ch.max_depth) c["min_depth"].fail("must not exceed max_depth");
    if (c.has("min_order")) ch.min_order = static_cast<int>(c["min_order"].integer(0, kMaxTreeDepth));
    if (c.has("max_order")) ch.max_order = static_cast<int>(c["max_order"].integer(0, kMaxTreeDepth));
    if (ch.min_order > ch.max_order) c["min_order"].fail("must not exceed max_order");
    return ch;
}

}  // namespace

RuleSet RuleSet::parse(std::string_view json_text, std::string_view origin, const ElementSet& elements) {
    const nlohmann::json doc = JsonField::parse(json_text, origin);
    const JsonField root(doc, "", origin);
    root.allow_only({"format", "name", "description", "common_name", "latin", "crown", "reference", "growth", "trunk", "seal_element",
                     "limits", "tropism", "foliage", "appearance", "pose", "rules"});
    if (root["format"].string() != "sylva-species/1") root["format"].fail("must be \"sylva-species/1\"");
    RuleSet rs;
    rs.name = root["name"].string();
    const bool name_ok = !rs.name.empty() && rs.name.size() <= 64 && std::all_of(rs.name.begin(), rs.name.end(), [](char ch) {
        return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-' || ch == '_';
    });
    if (!name_ok) root["name"].fail("must be 1 to 64 of a-z, 0-9, '-', '_'");
    if (root.has("description")) rs.description = root["description"].string();
    rs.common_name = root.has("common_name") ? root["common_name"].string() : rs.name;
    if (root.has("latin")) rs.latin = root["latin"].string();
    if (root.has("crown")) {
        const std::string c = root["crown"].string();
        if (c == "conical") rs.crown_class = CrownClass::Conical;
        else if (c == "broad") rs.crown_class = CrownClass::Broad;
        else root["crown"].fail("must be \"conical\" or \"broad\", got \"" + c + "\"");
    }
    if (root.has("reference")) {
        const auto ref = root["reference"];
        ref.allow_only({"height_m", "crown_width_m", "crown_base_m", "dbh_m", "source", "leaf_area_index", "leaf_area_index_source"});
        rs.reference.height_m = read_range(ref["height_m"], 1.0f, 80.0f);
        rs.reference.crown_width_m = read_range(ref["crown_width_m"], 0.2f, 60.0f);
        rs.reference.crown_base_m = read_range(ref["crown_base_m"], 0.0f, 60.0f);
        rs.reference.dbh_m = read_range(ref["dbh_m"], 0.01f, 5.0f);
        rs.reference.source = ref["source"].string();
        if (rs.reference.source.empty()) ref["source"].fail("must name the published source of the ranges");
        if (ref.has("leaf_area_index")) {
            rs.reference.leaf_area_index = read_range(ref["leaf_area_index"], 0.1f, 20.0f);
            rs.reference.leaf_area_index_source = ref["leaf_area_index_source"].string();
            if (rs.reference.leaf_area_index_source.empty())
                ref["leaf_area_index_source"].fail("must name the published source of the leaf area index range");
        }
    } else {
        rs.reference.height_m = {15.0f, 25.0f};  // no reference: trees of 15 to 25 m
    }
    if (root.has("growth")) {
        const auto g = root["growth"];
        g.allow_only({"max_height_m", "rate", "shape"});
        rs.growth.max_height_m = g["max_height_m"].real(1.0f, 100.0f);
        rs.growth.rate = g["rate"].real(0.001f, 1.0f);
        rs.growth.shape = g["shape"].real(0.2f, 5.0f);
        if (rs.growth.max_height_m <= rs.reference.height_m.max) g["max_height_m"].fail("must exceed the reference height's maximum");
    }

    const auto trunk = root["trunk"];
    trunk.allow_only({"element", "length", "radius_m"});
    rs.trunk_element = element_by_name(trunk["element"], elements);
    if (trunk.has("length")) rs.trunk_length = read_range(trunk["length"], 0.25f, 4.0f);
    if ((rs.trunk_length.min != 1.0f || rs.trunk_length.max != 1.0f) && !elements[static_cast<std::size_t>(rs.trunk_element)].stretchable)
        trunk["length"].fail("the trunk element cannot be stretched: length must be [1, 1]");
    rs.trunk_radius_m = read_range(trunk["radius_m"], 0.01f, 5.0f);

    rs.seal_element = element_by_name(root["seal_element"], elements);
    if (!elements[static_cast<std::size_t>(rs.seal_element)].leaf_faces.empty())
        root["seal_element"].fail("must name an element without leaf faces (an end piece)");

    const auto limits = root["limits"];
    limits.allow_only({"max_depth", "max_elements"});
    rs.max_depth = static_cast<int>(limits["max_depth"].integer(1, kMaxTreeDepth));
    const auto trunk_faces = static_cast<int>(elements[static_cast<std::size_t>(rs.trunk_element)].leaf_faces.size());
    rs.max_elements = static_cast<int>(limits["max_elements"].integer(1 + trunk_faces, kMaxElementsPerTree));

    if (root.has("tropism")) {
        const auto t = root["tropism"];
        t.allow_only({"direction", "strength"});
        const glm::vec3 d = t["direction"].vec3(-1.0f, 1.0f);
        if (glm::length(d) < 1e-3f) t["direction"].fail("must not be the zero vector");
        rs.tropism_direction = glm::normalize(d);
        rs.tropism_strength = t["strength"].real(0.0f, 100.0f);
    }
    if (root.has("foliage")) {
        const auto f = root["foliage"];
        f.allow_only({"size", "min_order", "anchor_probability", "leaf", "deciduous", "terminal", "litter"});
        if (f.has("leaf")) {
            rs.leaf = f["leaf"].string();
            if (rs.leaf.empty() || rs.leaf.size() > 64 || rs.leaf.find('/') != std::string::npos)
                f["leaf"].fail("must be the name of a leaf texture (a file stem in assets/foliage/)");
        }
        rs.foliage_size = f["size"].real(0.01f, 100.0f);
        rs.foliage_min_order = static_cast<int>(f["min_order"].integer(0, kMaxTreeDepth));
        rs.foliage_anchor_probability = f["anchor_probability"].real(0.0f, 1.0f);
        if (f.has("deciduous")) rs.deciduous = f["deciduous"].boolean();
        if (f.has("litter")) {
            const std::string litter = f["litter"].string();
            if (litter != "leaves" && litter != "needles") f["litter"].fail("must be \"leaves\" or \"needles\"");
            rs.needle_litter = litter == "needles";
        }
        rs.foliage_terminal = f.has("terminal") ? f["terminal"].boolean() : true;
    }
    if (root.has("pose")) {
        const auto p = root["pose"];
        p.allow_only({"rest_bend_deg", "rest_twist_deg", "droop_deg"});
        rs.rest_bend_deg = p["rest_bend_deg"].real(0.0f, 45.0f);
        rs.rest_twist_deg = p["rest_twist_deg"].real(0.0f, 180.0f);
        if (p.has("droop_deg")) rs.droop_deg = p["droop_deg"].real(0.0f, 45.0f);
    }
    if (root.has("appearance")) {
        const auto a = root["appearance"];
        a.allow_only({"bark_colour", "leaf_colour", "spring_leaf_colour", "autumn_leaf_colour", "bark_exemplar"});
        rs.bark_colour = a["bark_colour"].vec3(0.0f, 1.0f);
        rs.leaf_colour = a["leaf_colour"].vec3(0.0f, 1.0f);
        // A season's colour left out is the summer one.
        rs.spring_leaf_colour = a.has("spring_leaf_colour") ? a["spring_leaf_colour"].vec3(0.0f, 1.0f) : rs.leaf_colour;
        rs.autumn_leaf_colour = a.has("autumn_leaf_colour") ? a["autumn_leaf_colour"].vec3(0.0f, 1.0f) : rs.leaf_colour;
        if (a.has("bark_exemplar")) {
            rs.bark_exemplar = a["bark_exemplar"].string();
            if (rs.bark_exemplar.empty() || rs.bark_exemplar.size() > 64 || rs.bark_exemplar.find('/') != std::string::npos)
                a["bark_exemplar"].fail("must be the name of a bark exemplar (a file stem in assets/bark/)");
        }
    }

    rs.rules.assign(elements.size(), {});
    for (const auto& [name, faces] : root["rules"].members()) {
        const int e = elements.find(name);
        if (e < 0) faces.fail("is not an element of the element set");
        const Element& el = elements[static_cast<std::size_t>(e)];
        const auto list = faces.array(el.leaf_faces.size(), el.leaf_faces.size());
        for (const auto& fr : list) {
            fr.allow_only({"choices"});
            FaceRule rule;
            float total = 0.0f;
            for (const auto& c : fr["choices"].array(0, 64)) {
                rule.choices.push_back(read_choice(c, elements));
                total += rule.choices.back().weight;
            }
            if (!rule.choices.empty() && !(total > 0.0f)) fr["choices"].fail("weights must not all be 0");
            rs.rules[static_cast<std::size_t>(e)].push_back(std::move(rule));
        }
    }
    return rs;
}

float GrowthCurve::height_at(float age_years) const {
    return max_height_m * std::pow(1.0f - std::exp(-rate * std::max(age_years, 0.0f)), shape);
}

float GrowthCurve::age_at(float height_m) const {
    if (height_m >= max_height_m) return INFINITY;
    if (height_m <= 0.0f) return 0.0f;
    return -std::log(1.0f - std::pow(height_m / max_height_m, 1.0f / shape)) / rate;
}

RuleSet RuleSet::load(const std::filesystem::path& file, const ElementSet& elements) {
    return parse(read_file(file), file.string(), elements);
}

SpeciesLibrary SpeciesLibrary::load(const std::filesystem::path& dir, const ElementSet& elements) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw AssetError(dir.string() + ": species folder does not exist");
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    SpeciesLibrary lib;
    XXH3_state_t* h = XXH3_createState();
    XXH3_64bits_reset(h);
    for (const auto& f : files) {
        const std::string text = read_file(f);
        XXH3_64bits_update(h, text.data(), text.size());
        lib.species_.push_back(RuleSet::parse(text, f.string(), elements));
    }
    lib.content_hash_ = XXH3_64bits_digest(h);
    XXH3_freeState(h);
    if (lib.species_.empty()) throw AssetError(dir.string() + ": no species (*.json) found");
    std::sort(lib.species_.begin(), lib.species_.end(), [](const RuleSet& a, const RuleSet& b) { return a.name < b.name; });
    for (std::size_t i = 1; i < lib.species_.size(); ++i)
        if (lib.species_[i].name == lib.species_[i - 1].name)
            throw AssetError(dir.string() + ": two species are named '" + lib.species_[i].name + "'");
    return lib;
}

int SpeciesLibrary::find(std::string_view name) const {
    for (std::size_t i = 0; i < species_.size(); ++i)
        if (species_[i].name == name) return static_cast<int>(i);
    return -1;
}

std::vector<std::string> SpeciesLibrary::names() const {
    std::vector<std::string> n;
    for (const auto& s : species_) n.push_back(s.name);
    return n;
}

void SpeciesLibrary::set_leaf_areas(const Foliage& foliage) {
    for (auto& s : species_) s.unit_leaf_area = foliage.unit_leaf_area_of(s.leaf);
}

}  // namespace sylva::model
