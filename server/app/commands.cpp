// Subcommands of `sylva` as plain functions (grow, export, species; see commands.h).
#include "commands.h"

#include <iomanip>
#include <stdexcept>

#include "sylva/api/species.h"
#include "sylva/model/growth.h"
#include "sylva/model/tree_measure.h"
#include "sylva/model/tree_mesh.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/species_survey.h"

#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

namespace sylva::app {

int species_index(const Assets& assets, const std::string& name) {
    const int i = assets.species.find(name);
    if (i < 0) {
        std::string list;
        for (const auto& n : assets.species.names()) list += (list.empty() ? "" : ", ") + n;
        throw std::invalid_argument("unknown species '" + name + "' (known: " + list + ")");
    }
    return i;
}

int cmd_grow(const Assets& assets, const GrowOptions& opt, std::ostream& out) {
    const int s = species_index(assets, opt.species);
    const auto& rules = assets.species.species()[static_cast<std::size_t>(s)];
    const model::Tree tree = model::grow_tree(assets.elements, rules, s, opt.seed);
    const model::TreeStats st = model::compute_stats(assets.elements, tree);
    const auto& el = assets.elements.elements();
    if (opt.json) {
        out << "{\"species\":\"" << rules.name << "\",\"seed\":" << opt.seed << ",\"elements\":" << st.total_elements
            << ",\"elements_per_type\":{";
        for (std::size_t i = 0; i < el.size(); ++i) out << (i ? "," : "") << '"' << el[i].name << "\":" << st.elements_per_type[i];
        out << "},\"foliage_clusters\":" << st.foliage_clusters << ",\"max_depth\":" << st.max_depth << ",\"max_order\":" << st.max_order
            << std::fixed << std::setprecision(3) << ",\"height_m\":" << st.height_m << ",\"crown_width_m\":" << st.crown_width_m
            << ",\"trunk_radius_m\":" << tree.trunk_radius_m << ",\"hit_element_limit\":" << (tree.hit_element_limit ? "true" : "false")
            << ",\"topology_hash\":\"" << std::hex << std::setw(16) << std::setfill('0') << tree.topology_hash << "\"}\n"
            << std::dec;
        return 0;
    }
    out << "species        " << rules.name << "\n"
        << "seed           " << opt.seed << "\n"
        << "elements       " << st.total_elements << " (";
    for (std::size_t i = 0; i < el.size(); ++i) out << (i ? ", " : "") << el[i].name << " " << st.elements_per_type[i];
    out << ")\n"
        << "foliage        " << st.foliage_clusters << " clusters\n"
        << "depth          " << st.max_depth << " (branch order " << st.max_order << ")\n"
        << std::fixed << std::setprecision(2) << "height         " << st.height_m << " m\n"
        << "crown width    " << st.crown_width_m << " m\n"
        << "trunk radius   " << tree.trunk_radius_m << " m\n"
        << "element limit  " << (tree.hit_element_limit ? "reached" : "not reached") << " (" << rules.max_elements << ")\n"
        << "topology hash  " << std::hex << std::setw(16) << std::setfill('0') << tree.topology_hash << std::dec << std::setfill(' ')
        << "\n";
    return 0;
}

int cmd_export(const Assets& assets, const GrowOptions& opt, const std::filesystem::path& file, std::ostream& out) {
    const int s = species_index(assets, opt.species);
    const auto& rules = assets.species.species()[static_cast<std::size_t>(s)];
    const model::Tree tree = model::grow_tree(assets.elements, rules, s, opt.seed);
    const model::StaticMesh mesh = model::assemble_tree(assets.elements, tree);
    model::export_tree_glb(mesh, file, rules.name + "-" + std::to_string(opt.seed));
    out << "wrote " << file.string() << ": " << tree.instances.size() << " elements, " << mesh.positions.size() << " vertices, "
        << mesh.indices.size() / 3 << " triangles\n";
    return 0;
}

namespace {

struct Measured {
    model::Range height, crown_width, crown_base, dbh;
    int conical = 0;
    std::array<float, model::kProfileBands> profile{};  // mean of each band ÷ the widest band
    model::Range elements, clouds;                      // per tree
    model::Range leaf_area, crown_lai;                  // one-sided leaf area per tree, m²; over its crown's disc
    int at_element_limit = 0;
    int in_range = 0;                   // trees whose four dimensions all fall in the reference ranges
    std::array<int, 4> dim_in_range{};  // per dimension: height, crown width, crown base, dbh
    int n = 0;
};

bool within(float v, const model::Range& r) { return v >= r.min && v <= r.max; }

void add(model::Range& r, float v, bool first) {
    r.min = first ? v : std::min(r.min, v);
    r.max = first ? v : std::max(r.max, v);
}

Measured measure(const Assets& assets, int index, int n) {
    const auto& ref = assets.species.species()[static_cast<std::size_t>(index)].reference;
    Measured m;
    bool first = true;
    for (const auto& t : scene::survey_species(assets.elements, assets.species, index, n, assets.foliage.cloud.radius)) {
        const auto& d = t.dimensions;
        add(m.height, d.height_m, first);
        add(m.crown_width, d.crown_width_m, first);
        add(m.crown_base, d.crown_base_m, first);
        add(m.dbh, d.dbh_m, first);
        add(m.elements, static_cast<float>(t.elements), first);
        add(m.clouds, static_cast<float>(t.leaf_clouds), first);
        add(m.leaf_area, d.leaf_area_m2, first);
        add(m.crown_lai, d.crown_leaf_area_index(), first);
        m.at_element_limit += t.hit_element_limit ? 1 : 0;
        first = false;
        m.conical += model::profile_is_conical(d.profile_m) ? 1 : 0;
        const float widest = std::max(1e-6f, *std::max_element(d.profile_m.begin(), d.profile_m.end()));
        for (int b = 0; b < model::kProfileBands; ++b)
            m.profile[static_cast<std::size_t>(b)] += d.profile_m[static_cast<std::size_t>(b)] / widest / static_cast<float>(n);
        const bool ins[4] = {within(d.height_m, ref.height_m), within(d.crown_width_m, ref.crown_width_m),
                             within(d.crown_base_m, ref.crown_base_m), within(d.dbh_m, ref.dbh_m)};
        for (int q = 0; q < 4; ++q) m.dim_in_range[static_cast<std::size_t>(q)] += ins[q] ? 1 : 0;
        m.in_range += ins[0] && ins[1] && ins[2] && ins[3];
        ++m.n;
    }
    return m;
}

std::string range(const model::Range& r, int digits) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(digits) << r.min << "–" << r.max;
    return o.str();
}

}  // namespace

int cmd_species(const Assets& assets, const SpeciesOptions& opt, std::ostream& out) {
    const auto& all = assets.species.species();
    std::vector<Measured> measured;
    if (opt.measure > 0)
        for (std::size_t i = 0; i < all.size(); ++i) measured.push_back(measure(assets, static_cast<int>(i), opt.measure));
    if (opt.json) {
        nlohmann::json j = nlohmann::json::array();
        for (std::size_t i = 0; i < all.size(); ++i) {
            const auto& s = all[i];
            const auto r = [](const model::Range& x) { return nlohmann::json::array({x.min, x.max}); };
            nlohmann::json e = api::species_entry(s);  // as GET /v1/species answers it
            if (!measured.empty()) {
                const auto& m = measured[i];
                e["measured"] = {{"trees", m.n},
                                 {"height_m", r(m.height)},
                                 {"crown_width_m", r(m.crown_width)},
                                 {"crown_base_m", r(m.crown_base)},
                                 {"dbh_m", r(m.dbh)},
                                 {"conical", m.conical},
                                 {"profile", m.profile},
                                 {"elements", r(m.elements)},
                                 {"leaf_clouds", r(m.clouds)},
                                 {"leaf_area_m2", r(m.leaf_area)},
                                 {"crown_leaf_area_index", r(m.crown_lai)},
                                 {"at_element_limit", m.at_element_limit},
                                 {"in_range", m.in_range},
                                 {"in_range_by_dimension", m.dim_in_range}};
            }
            j.push_back(e);
        }
        out << j.dump(2) << "\n";
        return 0;
    }
    if (opt.markdown) {
        out << "# Species\n\n"
               "<!-- Generated by `sylva species --markdown` from assets/species/*.json; do not edit by hand. -->\n\n"
               "Every species is a rule set over the shared element set (docs/species-format.md). Each names the\n"
               "reference sizes of a mature, stand-grown tree of its kind, with their published source; the grown\n"
               "trees are measured against them (tests/unit/test_species.cpp): height, crown width (the mean of two\n"
               "perpendicular crown diameters), crown base (the height of the lowest live foliage) and the trunk\n"
               "diameter at 1.3 m (from the girth). A scene draws its trees' heights from the middle 90 % of the\n"
               "reference height unless it asks for a `height` or an `age` range (docs/scene.md). The `leaf` column\n"
               "names the shoot texture its leaf clouds and their impostors wear (assets/foliage/NAME.png); `bark`\n"
               "names its bark exemplar (assets/bark/NAME.png).\n\n"
               "| name | species | crown | height m | crown width m | crown base m | dbh m | leaf | bark |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& s : all)
            out << "| `" << s.name << "` | " << s.common_name << " (*" << s.latin << "*) | " << api::crown_name(s.crown_class) << " | "
                << range(s.reference.height_m, 0) << " | " << range(s.reference.crown_width_m, 0) << " | "
                << range(s.reference.crown_base_m, 0) << " | " << range(s.reference.dbh_m, 2) << " | " << s.leaf << " | " << s.bark_exemplar
                << " |\n";
        out << "\n";
        for (const auto& s : all) {
            out << "## " << s.common_name << " — `" << s.name << "`\n\n*" << s.latin << "*. " << s.description << "\n\n"
                << "- Reference: height " << range(s.reference.height_m, 0) << " m, crown width " << range(s.reference.crown_width_m, 0)
                << " m, crown base " << range(s.reference.crown_base_m, 0) << " m, trunk diameter at 1.3 m " << range(s.reference.dbh_m, 2)
                << " m.\n"
                << "- Source: " << s.reference.source << "\n";
            if (s.reference.leaf_area_index.max > 0.0f)
                out << "- Leaf area index of a closed stand (one-sided): " << range(s.reference.leaf_area_index, 1)
                    << "; the crown LAI its trees are drawn with is tested against it. Source: " << s.reference.leaf_area_index_source
                    << "\n";
            out << "- Growth curve (height over age, Chapman–Richards): " << std::fixed << std::setprecision(1) << s.growth.max_height_m
                << " m · (1 − e^(−" << std::setprecision(3) << s.growth.rate << " · age))^" << std::setprecision(2) << s.growth.shape
                << "; reaches " << std::setprecision(0) << s.reference.height_m.min << " m at " << s.growth.age_at(s.reference.height_m.min)
                << " years.\n\n";
            out.unsetf(std::ios::floatfield);
        }
        return 0;
    }
    out << std::left << std::setw(10) << "name" << std::setw(22) << "species" << std::setw(9) << "crown" << std::setw(11) << "height m"
        << std::setw(11) << "crown w m" << std::setw(11) << "base m" << std::setw(12) << "dbh m"
        << (measured.empty() ? "" : "measured (of n in range)") << "\n";
    for (std::size_t i = 0; i < all.size(); ++i) {
        const auto& s = all[i];
        out << std::setw(10) << s.name << std::setw(22) << s.common_name << std::setw(9) << api::crown_name(s.crown_class) << std::setw(11)
            << range(s.reference.height_m, 0) << std::setw(11) << range(s.reference.crown_width_m, 0) << std::setw(11)
            << range(s.reference.crown_base_m, 0) << std::setw(12) << range(s.reference.dbh_m, 2);
        if (!measured.empty()) {
            const auto& m = measured[i];
            out << "h " << range(m.height, 1) << ", w " << range(m.crown_width, 1) << ", base " << range(m.crown_base, 1) << ", dbh "
                << range(m.dbh, 2) << ", conical " << m.conical << "/" << m.n << ", in range " << m.in_range << "/" << m.n << " (h "
                << m.dim_in_range[0] << ", w " << m.dim_in_range[1] << ", base " << m.dim_in_range[2] << ", dbh " << m.dim_in_range[3]
                << "), elements " << range(m.elements, 0) << " (" << m.at_element_limit << " at the limit), clouds " << range(m.clouds, 0)
                << ", leaf area " << range(m.leaf_area, 0) << " m², crown LAI " << range(m.crown_lai, 1);
        }
        out << "\n";
    }
    return 0;
}

}  // namespace sylva::app
