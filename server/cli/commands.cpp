// Subcommands of `sylva` as plain functions (grow, export, species; see commands.h).
#include "commands.h"

#include <iomanip>
#include <stdexcept>

#include "sylva/model/growth.h"
#include "sylva/model/tree_mesh.h"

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
        out << "{\"species\":\"" << rules.name << "\",\"seed\":" << opt.seed
            << ",\"elements\":" << st.total_elements << ",\"elements_per_type\":{";
        for (std::size_t i = 0; i < el.size(); ++i)
            out << (i ? "," : "") << '"' << el[i].name << "\":" << st.elements_per_type[i];
        out << "},\"foliage_clusters\":" << st.foliage_clusters << ",\"max_depth\":" << st.max_depth
            << ",\"max_order\":" << st.max_order << std::fixed << std::setprecision(3)
            << ",\"height_m\":" << st.height_m << ",\"crown_width_m\":" << st.crown_width_m
            << ",\"trunk_radius_m\":" << tree.trunk_radius_m
            << ",\"hit_element_limit\":" << (tree.hit_element_limit ? "true" : "false")
            << ",\"topology_hash\":\"" << std::hex << std::setw(16) << std::setfill('0')
            << tree.topology_hash << "\"}\n"
            << std::dec;
        return 0;
    }
    out << "species        " << rules.name << "\n"
        << "seed           " << opt.seed << "\n"
        << "elements       " << st.total_elements << " (";
    for (std::size_t i = 0; i < el.size(); ++i)
        out << (i ? ", " : "") << el[i].name << " " << st.elements_per_type[i];
    out << ")\n"
        << "foliage        " << st.foliage_clusters << " clusters\n"
        << "depth          " << st.max_depth << " (branch order " << st.max_order << ")\n"
        << std::fixed << std::setprecision(2) << "height         " << st.height_m << " m\n"
        << "crown width    " << st.crown_width_m << " m\n"
        << "trunk radius   " << tree.trunk_radius_m << " m\n"
        << "element limit  " << (tree.hit_element_limit ? "reached" : "not reached") << " ("
        << rules.max_elements << ")\n"
        << "topology hash  " << std::hex << std::setw(16) << std::setfill('0')
        << tree.topology_hash << std::dec << std::setfill(' ') << "\n";
    return 0;
}

int cmd_export(const Assets& assets, const GrowOptions& opt, const std::filesystem::path& file,
               std::ostream& out) {
    const int s = species_index(assets, opt.species);
    const auto& rules = assets.species.species()[static_cast<std::size_t>(s)];
    const model::Tree tree = model::grow_tree(assets.elements, rules, s, opt.seed);
    const model::StaticMesh mesh = model::assemble_tree(assets.elements, tree);
    model::export_tree_glb(mesh, file, rules.name + "-" + std::to_string(opt.seed));
    out << "wrote " << file.string() << ": " << tree.instances.size() << " elements, "
        << mesh.positions.size() << " vertices, " << mesh.indices.size() / 3 << " triangles\n";
    return 0;
}

int cmd_species(const Assets& assets, std::ostream& out) {
    for (const auto& s : assets.species.species())
        out << s.name << "\t" << s.description << "\n";
    return 0;
}

}  // namespace sylva::app
