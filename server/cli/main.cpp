// sylva: grow, inspect and export procedural trees (later: render, serve, bench).
#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "assets.h"
#include "commands.h"
#include "sylva/model/error.h"

int main(int argc, char** argv) {
    CLI::App app{"Sylva: procedural, animated forests from a finite element set", "sylva"};
    app.set_version_flag("--version", SYLVA_VERSION);
    app.require_subcommand(1);
    std::string assets_flag;
    app.add_option("--assets", assets_flag,
                   "asset folder (elements/, species/); default $SYLVA_ASSETS or the built-in one");

    sylva::app::GrowOptions grow;
    std::string out_file = "tree.glb";
    auto add_tree_options = [&](CLI::App* c) {
        c->add_option("--species", grow.species, "species name (see `sylva species`)")
            ->capture_default_str();
        c->add_option("--seed", grow.seed, "growth seed")->capture_default_str();
    };
    CLI::App* grow_cmd = app.add_subcommand("grow", "grow one tree and print its statistics");
    add_tree_options(grow_cmd);
    grow_cmd->add_flag("--json", grow.json, "print the statistics as JSON");
    CLI::App* export_cmd =
        app.add_subcommand("export", "grow one tree and write it as glTF binary (.glb)");
    add_tree_options(export_cmd);
    export_cmd->add_option("-o,--output", out_file, "output file")->capture_default_str();
    CLI::App* species_cmd = app.add_subcommand("species", "list the species");

    CLI11_PARSE(app, argc, argv);
    try {
        const auto assets = sylva::app::load_assets(sylva::app::resolve_assets_dir(assets_flag));
        if (grow_cmd->parsed()) return sylva::app::cmd_grow(assets, grow, std::cout);
        if (export_cmd->parsed()) return sylva::app::cmd_export(assets, grow, out_file, std::cout);
        if (species_cmd->parsed()) return sylva::app::cmd_species(assets, std::cout);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sylva: %s\n", e.what());
        return 1;
    }
    return 0;
}
