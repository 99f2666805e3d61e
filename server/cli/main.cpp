// sylva: grow, inspect and export procedural trees (later: render, serve, bench).
#include <cstdio>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "assets.h"
#include "commands.h"
#include "render_command.h"
#include "sylva/scene/scene.h"
#include "sylva/scene/schema_docs.h"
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
    sylva::app::RenderOptions render;
    CLI::App* render_cmd = app.add_subcommand("render", "render a scene (JSON, schema/scene.schema.json) to PNG or EXR");
    render_cmd->add_option("scene", render.scene, "scene file, or - for standard input")->required();
    render_cmd->add_option("-o,--output", render.output, "output file (.png or .exr)")->capture_default_str();
    render_cmd->add_option("--device", render.device, "Vulkan device: name substring or index (default $SYLVA_DEVICE, else a GPU, else lavapipe)");
    render_cmd->add_flag("--validation", render.validation, "enable Vulkan validation layers; any warning fails");

    bool schema_markdown = false;
    CLI::App* schema_cmd = app.add_subcommand("schema", "print the scene schema (JSON Schema), or its reference as Markdown");
    schema_cmd->add_flag("--markdown", schema_markdown, "the generated reference (docs/scene.md)");

    CLI11_PARSE(app, argc, argv);
    if (schema_cmd->parsed()) {
        if (schema_markdown) std::cout << sylva::scene::schema_markdown(sylva::scene::scene_schema());
        else std::cout << sylva::scene::scene_schema_text();
        return 0;
    }
    try {
        const auto assets = sylva::app::load_assets(sylva::app::resolve_assets_dir(assets_flag));
        if (grow_cmd->parsed()) return sylva::app::cmd_grow(assets, grow, std::cout);
        if (export_cmd->parsed()) return sylva::app::cmd_export(assets, grow, out_file, std::cout);
        if (species_cmd->parsed()) return sylva::app::cmd_species(assets, std::cout);
        if (render_cmd->parsed()) return sylva::app::cmd_render(assets, render, std::cout);
    } catch (const sylva::scene::SceneError& e) {
        for (const auto& i : e.issues()) std::fprintf(stderr, "sylva: scene %s: %s\n", i.field.c_str(), i.message.c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sylva: %s\n", e.what());
        return 1;
    }
    return 0;
}
