// sylva: grow, inspect and export procedural trees (later: render, serve, bench).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "allocator.h"
#include "assets.h"
#include "batch_bench.h"
#include "batch_command.h"
#include "bench_command.h"
#include "commands.h"
#include "render_command.h"
#include "serve_command.h"
#include "sylva/batch/job.h"
#include "sylva/model/error.h"
#include "sylva/scene/scene.h"
#include "sylva/scene/schema_docs.h"

int main(int argc, char** argv) {
    sylva::app::tune_allocator();
    CLI::App app{"Sylva: procedural, animated forests from a finite element set", "sylva"};
    app.set_version_flag("--version", SYLVA_VERSION);
    app.require_subcommand(1);
    std::string assets_flag;
    app.add_option("--assets", assets_flag, "asset folder (elements/, species/); default $SYLVA_ASSETS or the built-in one");

    sylva::app::GrowOptions grow;
    std::string out_file = "tree.glb";
    auto add_tree_options = [&](CLI::App* c) {
        c->add_option("--species", grow.species, "species name (see `sylva species`)")->capture_default_str();
        c->add_option("--seed", grow.seed, "growth seed")->capture_default_str();
    };
    CLI::App* grow_cmd = app.add_subcommand("grow", "grow one tree and print its statistics");
    add_tree_options(grow_cmd);
    grow_cmd->add_flag("--json", grow.json, "print the statistics as JSON");
    CLI::App* export_cmd =
        app.add_subcommand("export", "write a scene's forest as glTF binary (.glb; without a scene: grow one tree and write it)");
    sylva::app::RenderOptions export_opt;
    export_opt.output = "";
    add_tree_options(export_cmd);
    export_cmd->add_option("scene", export_opt.scene, "scene file (JSON, schema/scene.schema.json), or - for standard input");
    export_cmd->add_option("-o,--output", out_file, "output file (default forest.glb with a scene, else tree.glb)");
    export_cmd->add_flag("--flat", export_opt.flat, "every tree its own node, no EXT_mesh_gpu_instancing (output.gltf.flat)");
    export_cmd->add_option("--device", export_opt.device, "Vulkan device (its leaf and bark assets; nothing is drawn)");
    CLI::App* species_cmd = app.add_subcommand("species", "list the species with their reference sizes");
    sylva::app::SpeciesOptions species_opt;
    species_cmd->add_option("--measure", species_opt.measure, "grow this many seeds of each species and measure them")
        ->check(CLI::Range(1, 1000));
    species_cmd->add_flag("--json", species_opt.json, "print JSON");
    species_cmd->add_flag("--markdown", species_opt.markdown, "print docs/species.md");
    sylva::app::RenderOptions render;
    CLI::App* render_cmd = app.add_subcommand("render", "render a scene (JSON, schema/scene.schema.json) to PNG or EXR");
    render_cmd->add_option("scene", render.scene, "scene file, or - for standard input")->required();
    render_cmd->add_option("-o,--output", render.output, "output file (.png, .jpg, .webp, .exr or .gif)")->capture_default_str();
    render_cmd->add_option("--device", render.device,
                           "Vulkan device: name substring or index (default $SYLVA_DEVICE, else a GPU, else lavapipe)");
    render_cmd->add_flag("--validation", render.validation, "enable Vulkan validation layers; any warning fails");

    sylva::http::ServerConfig serve;
    CLI::App* serve_cmd = app.add_subcommand("serve", "run the HTTP service");
    serve_cmd->add_option("--host", serve.host, "address to bind ($SYLVA_HOST)")->capture_default_str();
    serve_cmd->add_option("--port", serve.port, "port, 0 for any ($SYLVA_PORT)")->capture_default_str();
    serve_cmd->add_option("--metrics-port", serve.metrics_port, "serve /metrics on this port instead ($SYLVA_METRICS_PORT)");
    serve_cmd->add_option("--workers", serve.http_threads, "HTTP threads ($SYLVA_WORKERS)")
        ->capture_default_str()
        ->check(CLI::Range(1, 256));
    serve_cmd->add_option("--queue", serve.queue, "render jobs that may wait ($SYLVA_QUEUE)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1024));
    serve_cmd->add_option("--max-body", serve.max_body, "largest request body, bytes ($SYLVA_MAX_BODY)")
        ->capture_default_str()
        ->check(CLI::Range(256, 16 << 20));
    serve_cmd->add_option("--request-timeout", serve.request_timeout_s, "seconds a render may wait and run ($SYLVA_REQUEST_TIMEOUT)")
        ->capture_default_str()
        ->check(CLI::Range(1, 3600));
    serve_cmd
        ->add_option("--bench-max-seconds", serve.bench_max_seconds,
                     "cap of a POST /v1/benchmark's time budget, seconds ($SYLVA_BENCH_MAX_SECONDS)")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 3600.0));
    serve_cmd
        ->add_option("--tree-cache-mb", serve.tree_cache_mb, "bound of the cache of grown forests, MiB, 0 for off ($SYLVA_TREE_CACHE_MB)")
        ->capture_default_str()
        ->check(CLI::Range(0, 1 << 20));
    serve_cmd->add_option("--jobs-dir", serve.jobs_dir,
                          "folder of the batch jobs' shards and state, taken back at start (jobs resume) ($SYLVA_JOBS_DIR; default "
                          "$SYLVA_STATE_DIR/jobs, else a temporary folder)");
    serve_cmd
        ->add_option("--jobs-max", serve.jobs_max,
                     "batch jobs held at once, queued to expired; 0 turns the job routes off ($SYLVA_JOBS_MAX)")
        ->capture_default_str()
        ->check(CLI::Range(0, 10000));
    serve_cmd->add_option("--jobs-disk-mb", serve.jobs_disk_mb, "disk all batch jobs' shards may take, MiB ($SYLVA_JOBS_DISK_MB)")
        ->capture_default_str()
        ->check(CLI::Range(1, 1 << 24));
    serve_cmd
        ->add_option("--job-max-frames", serve.job_max_frames,
                     "frames a batch job over HTTP may have; larger ones are for `sylva batch` ($SYLVA_JOB_MAX_FRAMES)")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000000));
    serve_cmd
        ->add_option("--job-max-work-seconds", serve.job_max_work_s,
                     "estimated work a batch job over HTTP may take, seconds ($SYLVA_JOB_MAX_WORK_SECONDS)")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 1e6));
    serve_cmd->add_option("--job-ttl", serve.job_ttl_s, "seconds a finished batch job and its shards are kept ($SYLVA_JOB_TTL)")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 30.0 * 86400));
    serve_cmd->add_option("--device", serve.device, "Vulkan device: name substring or index ($SYLVA_DEVICE)");
    serve_cmd->add_flag("--fault-injection", serve.fault_injection, "tests only: honour X-Sylva-Fault request headers");
    CLI::App* health_cmd = app.add_subcommand("health", "probe a running service's /healthz (exit 0 when healthy)");
    std::string health_host = "127.0.0.1";
    int health_port = 8080;
    health_cmd->add_option("--host", health_host)->capture_default_str();
    health_cmd->add_option("--port", health_port, "port (default $SYLVA_PORT, else 8080)")->capture_default_str();

    sylva::app::BenchCommandOptions bench;
    CLI::App* bench_cmd = app.add_subcommand("bench", "measure FPS against tree count (the paper's table) on this device");
    bench_cmd->add_option("--counts", bench.counts, "tree counts, one row each")->capture_default_str()->delimiter(',');
    bench_cmd->add_option("--frames", bench.frames, "timed frames a row")->capture_default_str();
    bench_cmd->add_option("--width", bench.width)->capture_default_str();
    bench_cmd->add_option("--height", bench.height)->capture_default_str();
    bench_cmd->add_option("--foliage", bench.foliage, "impostor, geometry, billboard or none")->capture_default_str();
    bench_cmd->add_option("--batching", bench.batching, "instanced or per_element")->capture_default_str();
    bench_cmd->add_option("--quality", bench.quality, "a scene's quality object as JSON, e.g. '{\"lod\": {\"cull_px\": 0.5}}'")
        ->capture_default_str();
    bench_cmd->add_flag("--no-fixed-camera", bench.no_fixed_camera,
                        "skip the fixed_camera variant (the default's camera orbits; fixed_camera keeps its first view)");
    bench_cmd->add_flag(
        "--ablations", bench.ablations,
        "also per_element, instanced, no_lod, foliage_geometry, no_shadows, no_ambient_occlusion and no_floor, with ratios");
    bench_cmd->add_option("--no-lod-max-trees", bench.no_lod_max_trees,
                          "largest count the no-LOD rows and the SSIM check run at (default 10 on CPU devices, 1000 on GPUs)");
    bench_cmd->add_option("--time-budget", bench.time_budget_s, "seconds; rows not started in time are reported as not reached")
        ->capture_default_str();
    bench_cmd->add_option("--json", bench.json, "write the JSON report here (- for standard output)");
    bench_cmd->add_option("--markdown", bench.markdown, "write the markdown table here");
    bench_cmd->add_option("--svg", bench.svg, "write the FPS plot here");
    bench_cmd->add_option("--device", bench.device, "Vulkan device: name substring or index");
    bench_cmd->add_flag("--still", bench.still,
                        "the still benchmark instead: a still request's cost end to end and by phase, then HTTP throughput");
    bench_cmd->add_option("--repeats", bench.repeats, "--still: requests a measure (medians)")
        ->capture_default_str()
        ->check(CLI::Range(1, 20));
    bench_cmd->add_option("--throughput-trees", bench.throughput_trees, "--still: trees of the HTTP throughput scene (0: skip)")
        ->capture_default_str();
    bench_cmd->add_option("--concurrency", bench.concurrency, "--still: concurrent HTTP clients, one measure each")
        ->capture_default_str()
        ->delimiter(',');
    bench_cmd->add_option("--throughput-seconds", bench.throughput_s, "--still: seconds of each throughput measure")->capture_default_str();

    sylva::app::BatchOptions batch;
    CLI::App* batch_cmd =
        app.add_subcommand("batch", "render a job file (schema/job.schema.json) into WebDataset shards with a manifest; resumable");
    batch_cmd->add_option("job", batch.job, "job file, or - for standard input")->required();
    batch_cmd->add_option("-o,--out", batch.out, "output folder (shards, their records, manifest.json)");
    batch_cmd->add_option("--shard", batch.shard,
                          "this part's index, 0 to --shards - 1 (default: $JOB_COMPLETION_INDEX with --shards, else 0)");
    batch_cmd->add_option("--shards", batch.shards, "parts the job is split into; part I renders the shards s with s mod N = I")
        ->check(CLI::Range(1, 100000));
    batch_cmd->add_option("--device", batch.device,
                          "Vulkan device: name substring or index (default $SYLVA_DEVICE, else a GPU, else lavapipe)");
    batch_cmd->add_flag("--validation", batch.validation, "enable Vulkan validation layers; any warning fails");
    batch_cmd->add_flag("--check", batch.check, "validate the job and print its frames and shards; render nothing");

    sylva::app::BatchBenchOptions batch_bench;
    bool batch_throughput = false;
    bench_cmd->add_flag(
        "--batch-throughput", batch_throughput,
        "the batch benchmark instead: `sylva batch` against the same frames over HTTP, and the estimate against the measured time");
    bench_cmd->add_option("--batch-trees", batch_bench.trees, "--batch-throughput: tree counts, one row each")
        ->capture_default_str()
        ->delimiter(',');
    bench_cmd->add_option("--batch-frames", batch_bench.frames, "--batch-throughput: frames a row")
        ->capture_default_str()
        ->check(CLI::Range(2, 100000));

    bool schema_markdown = false;
    CLI::App* schema_cmd = app.add_subcommand("schema", "print the scene schema (JSON Schema), or its reference as Markdown");
    schema_cmd->add_flag("--markdown", schema_markdown, "the generated reference (docs/scene.md)");
    bool schema_job = false;
    schema_cmd->add_flag("--job", schema_job, "the batch job file's schema instead (docs/job.md with --markdown)");

    CLI11_PARSE(app, argc, argv);
    if (health_cmd->parsed()) {
        if (!health_cmd->count("--port"))
            if (const char* v = std::getenv("SYLVA_PORT"); v && *v) health_port = std::atoi(v);
        return sylva::app::cmd_health(health_host, health_port);
    }
    if (schema_cmd->parsed()) {
        const sylva::scene::JsonSchema& schema = schema_job ? sylva::batch::job_schema() : sylva::scene::scene_schema();
        if (schema_markdown && schema_job) {
            // The generator's heading names the scene reference; the job's is its own.
            std::string md = sylva::scene::schema_markdown(schema);
            const auto swap = [&](const std::string& from, const std::string& to) {
                if (const auto at = md.find(from); at != std::string::npos) md.replace(at, from.size(), to);
            };
            swap("# Scene reference", "# Batch job reference");
            swap("`schema/scene.schema.json` by `sylva schema --markdown`", "`schema/job.schema.json` by `sylva schema --job --markdown`");
            std::cout << md;
        } else if (schema_markdown) std::cout << sylva::scene::schema_markdown(schema);
        else std::cout << (schema_job ? sylva::batch::job_schema_text() : sylva::scene::scene_schema_text());
        return 0;
    }
    try {
        const auto assets = sylva::app::load_assets(sylva::app::resolve_assets_dir(assets_flag));
        if (grow_cmd->parsed()) return sylva::app::cmd_grow(assets, grow, std::cout);
        if (export_cmd->parsed() && !export_opt.scene.empty()) {
            export_opt.output = export_cmd->count("--output") ? out_file : "forest.glb";
            if (export_opt.output.extension() != ".glb")
                throw std::invalid_argument("sylva export writes .glb, got '" + export_opt.output.string() + "'");
            return sylva::app::cmd_render(assets, export_opt, std::cout);
        }
        if (export_cmd->parsed()) return sylva::app::cmd_export(assets, grow, out_file, std::cout);
        if (species_cmd->parsed()) return sylva::app::cmd_species(assets, species_opt, std::cout);
        if (render_cmd->parsed()) return sylva::app::cmd_render(assets, render, std::cout);
        if (bench_cmd->parsed() && batch_throughput) {
            if (bench_cmd->count("--width")) batch_bench.width = bench.width;
            if (bench_cmd->count("--height")) batch_bench.height = bench.height;
            batch_bench.device = bench.device;
            batch_bench.json = bench.json;
            batch_bench.markdown = bench.markdown;
            return sylva::app::cmd_bench_batch(assets, batch_bench, std::cout);
        }
        if (bench_cmd->parsed()) return sylva::app::cmd_bench(assets, bench, std::cout);
        if (batch_cmd->parsed()) return sylva::app::cmd_batch(assets, batch, std::cout);
        if (serve_cmd->parsed()) {
            // Every flag given on the command line wins over its environment variable.
            std::vector<std::string> given;
            for (const CLI::Option* o : serve_cmd->get_options())
                if (o->count() > 0)
                    for (const auto& name : o->get_lnames()) given.push_back("--" + name);
            sylva::app::apply_environment(serve, given);
            return sylva::app::cmd_serve(assets, serve);
        }
    } catch (const sylva::scene::SceneError& e) {
        for (const auto& i : e.issues()) std::fprintf(stderr, "sylva: scene %s: %s\n", i.field.c_str(), i.message.c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sylva: %s\n", e.what());
        return 1;
    }
    return 0;
}
