// The OpenAPI description, generated from the scene schema (see openapi.h).
#include "sylva/api/openapi.h"

#include <string>

#include "sylva/api/negotiate.h"
#include "sylva/scene/output_format.h"

namespace sylva::api {

using nlohmann::json;

namespace {

constexpr const char* kEmbedded = "#/components/schemas/Scene/$defs/";
constexpr const char* kLocal = "#/$defs/";

void rewrite_refs(json& j, const std::string& from, const std::string& to) {
    if (j.is_object()) {
        for (auto& [k, v] : j.items()) {
            if (k == "$ref" && v.is_string() && v.get<std::string>().rfind(from, 0) == 0) v = to + v.get<std::string>().substr(from.size());
            else rewrite_refs(v, from, to);
        }
    } else if (j.is_array()) {
        for (auto& v : j) rewrite_refs(v, from, to);
    }
}

// What POST /v1/render answers: every output format's media type (scene::kOutputFormats),
// and the JSON envelope.
json render_content() {
    json content;
    for (const auto& f : scene::kOutputFormats)
        content[std::string(f.media_type)] = {{"schema", {{"type", "string"}, {"contentMediaType", std::string(f.media_type)}}}};
    content["application/json"] = {{"schema", {{"$ref", "#/components/schemas/RenderResult"}}}};
    return content;
}

json error_response(const char* description) {
    return {{"description", description}, {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Error"}}}}}}}};
}

// The refusals both POST routes share (pre-routing, parsing, the queue), with the route's
// own 422.
json with_post_errors(const char* unprocessable) {
    return {{"400", error_response("Malformed JSON")},
            {"401", error_response("Missing or wrong bearer token")},
            {"406", error_response("No acceptable representation")},
            {"411", error_response("Chunked or length-less body")},
            {"413", error_response("Body over the size limit")},
            {"415", error_response("Content-Type is not application/json")},
            {"422", error_response(unprocessable)},
            {"503", error_response("Queue full, deadline passed, or not ready; see Retry-After")}};
}

}  // namespace

// The batch job routes: the Job schema (its scene the Scene schema), submission, status,
// shards, manifest, cancellation and the estimate.
static void add_job_paths(json& doc, json job) {
    job.erase("$schema");
    job.erase("$id");
    rewrite_refs(job, kLocal, "#/components/schemas/Job/$defs/");
    job["properties"]["scene"] = {{"$ref", "#/components/schemas/Scene"}};
    doc["components"]["schemas"]["Job"] = job;
    doc["components"]["schemas"]["JobStatus"] = {
        {"type", "object"},
        {"required", {"id", "state", "frames", "frames_done", "shards"}},
        {"properties",
         {{"id", {{"type", "string"}}},
          {"state", {{"enum", {"queued", "running", "done", "failed", "cancelled"}}}},
          {"job_xxh128", {{"type", "string"}}},
          {"frames", {{"type", "integer"}}},
          {"frames_done", {{"type", "integer"}}},
          {"progress", {{"type", "number"}}},
          {"queue_position", {{"type", "integer"}}},
          {"bytes", {{"type", "integer"}, {"description", "on disk, shards finished so far"}}},
          {"shards",
           {{"type", "array"},
            {"items",
             {{"type", "object"},
              {"properties",
               {{"shard", {{"type", "integer"}}},
                {"frames", {{"type", "integer"}}},
                {"state", {{"enum", {"pending", "done"}}}},
                {"href", {{"type", "string"}}}}}}}}},
          {"manifest", {{"type", {"string", "null"}}}},
          {"expires_in_s", {{"type", "number"}, {"description", "a finished job and its shards are deleted then"}}},
          {"error", {{"type", {"object", "null"}}}}}}};
    const json id = {{"name", "id"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "string"}}}};
    const json secured = json::array({json::object(), {{"bearer", json::array()}}});
    const json status = {{"application/json", {{"schema", {{"$ref", "#/components/schemas/JobStatus"}}}}}};
    const json not_found = error_response("No such job (finished jobs expire)");
    doc["paths"]["/v1/jobs"]["post"] = {
        {"summary", "Submit a batch job (answered at once; rendered frame by frame through the render queue)"},
        {"description",
         "The job's frames go into WebDataset tar shards as `sylva batch` writes them. Refused with 422 job_too_large "
         "beyond the replica's limits (frames, estimated work, disk): such jobs are for `sylva batch` or the Kubernetes "
         "Indexed Job in deploy/k8s/batch. A full job store answers 503 with Retry-After."},
        {"operationId", "submitJob"},
        {"security", secured},
        {"parameters", json::array({{{"name", "Idempotency-Key"},
                                     {"in", "header"},
                                     {"schema", {{"type", "string"}, {"maxLength", 255}}},
                                     {"description", "a retried submission with the same key (and job) is the same job"}}})},
        {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Job"}}}}}}}}},
        {"responses",
         {{"202",
           {{"description", "Accepted; Location names the job"},
            {"headers", {{"Location", {{"schema", {{"type", "string"}}}}}}},
            {"content", status}}}}}};
    doc["paths"]["/v1/jobs"]["post"]["responses"].update(with_post_errors("An invalid job: the field inside the job, or job_too_large"));
    doc["paths"]["/v1/jobs"]["post"]["responses"]["500"] =
        error_response("job_store_io: the job's state could not be written to the jobs folder");
    doc["paths"]["/v1/jobs/{id}"]["get"] = {
        {"summary", "A job's state and progress, with its shards' links"},
        {"operationId", "getJob"},
        {"security", secured},
        {"parameters", json::array({id})},
        {"responses", {{"200", {{"description", "The job"}, {"content", status}}}, {"404", not_found}}}};
    doc["paths"]["/v1/jobs/{id}"]["delete"] = {{"summary", "Cancel a job and delete its shards"},
                                               {"operationId", "deleteJob"},
                                               {"security", secured},
                                               {"parameters", json::array({id})},
                                               {"responses",
                                                {{"204", {{"description", "Deleted"}}},
                                                 {"202", {{"description", "Being rendered: stops after its current frame, then deleted"}}},
                                                 {"404", not_found}}}};
    doc["paths"]["/v1/jobs/{id}/shards/{shard}"]["get"] = {
        {"summary", "A finished shard (WebDataset tar)"},
        {"operationId", "getJobShard"},
        {"security", secured},
        {"parameters", json::array({id, {{"name", "shard"}, {"in", "path"}, {"required", true}, {"schema", {{"type", "integer"}}}}})},
        {"responses",
         {{"200", {{"description", "The shard"}, {"content", {{"application/x-tar", {{"schema", {{"type", "string"}}}}}}}}},
          {"404", not_found},
          {"409", error_response("Not finished yet; see Retry-After")}}}};
    doc["paths"]["/v1/jobs/{id}/manifest"]["get"] = {
        {"summary", "The manifest of a finished job: frame to shard, checksums, each frame's scene"},
        {"operationId", "getJobManifest"},
        {"security", secured},
        {"parameters", json::array({id})},
        {"responses",
         {{"200", {{"description", "The manifest"}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}},
          {"404", not_found},
          {"409", error_response("The job is not done")}}}};
    doc["paths"]["/v1/estimate"]["post"] = {
        {"summary", "The admission's prediction for a scene or a job, without rendering"},
        {"description",
         "Device memory, work seconds, triangles and frames, and whether a replica would admit it (for a job: from up to "
         "5 of its frames, and whether this replica would take it as an HTTP job)."},
        {"operationId", "estimate"},
        {"security", secured},
        {"requestBody",
         {{"required", true},
          {"content",
           {{"application/json",
             {{"schema",
               {{"oneOf", json::array({{{"$ref", "#/components/schemas/Scene"}}, {{"$ref", "#/components/schemas/Job"}}})}}}}}}}}},
        {"responses",
         {{"200", {{"description", "The estimate"}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}}}}};
    const json species_item = {{"type", "object"},
                               {"required", {"name", "common_name", "latin", "crown", "reference", "default_height_m"}},
                               {"properties",
                                {{"name", {{"type", "string"}}},
                                 {"common_name", {{"type", "string"}}},
                                 {"latin", {{"type", "string"}}},
                                 {"crown", {{"type", "string"}, {"enum", {"broad", "conical"}}}},
                                 {"description", {{"type", "string"}}},
                                 {"leaf", {{"type", "string"}}},
                                 {"bark", {{"type", "string"}}},
                                 {"deciduous", {{"type", "boolean"}}},
                                 {"reference", {{"type", "object"}}},
                                 {"default_height_m", {{"type", "array"}, {"items", {{"type", "number"}}}}},
                                 {"default_age_years", {{"type", "array"}, {"items", {{"type", json::array({"number", "null"})}}}}}}}};
    const json species_list = {
        {"type", "object"}, {"required", {"species"}}, {"properties", {{"species", {{"type", "array"}, {"items", species_item}}}}}};
    doc["paths"]["/v1/species"]["get"] = {
        {"summary", "The species of the asset set"},
        {"description",
         "Every species a scene may name in forest.species, by name: its common and Latin name, crown form, description, "
         "leaf texture and bark exemplar, whether it is deciduous, its published reference sizes (height, crown width, "
         "crown base, trunk diameter at 1.3 m, leaf area index) with their source, the heights a scene draws for it by "
         "default and the ages (years) its growth curve gives for them (`sylva species --json` prints the same list)."},
        {"operationId", "listSpecies"},
        {"security", secured},
        {"responses",
         {{"200", {{"description", "The species"}, {"content", {{"application/json", {{"schema", species_list}}}}}}},
          {"401", error_response("Missing or wrong bearer token")}}}};
    // A server started with --jobs-max 0 (the Kubernetes Deployment: a job would live on
    // one replica of several) has no job store; every job route says so.
    const json off = error_response("Batch jobs are off on this server (--jobs-max 0): use `sylva batch` or the Indexed Job");
    for (const char* path : {"/v1/jobs", "/v1/jobs/{id}", "/v1/jobs/{id}/shards/{shard}", "/v1/jobs/{id}/manifest"})
        for (auto& op : doc["paths"][path]) op["responses"]["501"] = off;
    doc["paths"]["/v1/estimate"]["post"]["responses"].update(with_post_errors("An invalid scene or job: the field and what is allowed"));
}

json openapi_document(const scene::JsonSchema& scene_schema, std::string_view version, const json& benchmark_request,
                      const json& benchmark_report, const json& still_report, const json& job_schema) {
    json scene = scene_schema.raw();
    scene.erase("$schema");
    scene.erase("$id");
    rewrite_refs(scene, kLocal, kEmbedded);

    const json text_ok = {{"description", "OK"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}};
    json doc = {
        {"openapi", "3.1.0"},
        {"info",
         {{"title", "Sylva"},
          {"version", std::string(version)},
          {"description", "Procedural, animated forests rendered headless with Vulkan."}}},
        {"paths",
         {{"/v1/render",
           {{"post",
             {{"summary", "Render a scene to an image"},
              {"operationId", "render"},
              {"security", json::array({json::object(), {{"bearer", json::array()}}})},
              {"parameters", json::array({{{"name", "Accept"},
                                           {"in", "header"},
                                           {"schema", {{"type", "string"}}},
                                           {"description", "when output.format is absent, one of " + acceptable_types(false) +
                                                               " (application/x-tar: the ground-truth bundle, docs/training-data.md); "
                                                               "a scene with lidar, one of " +
                                                               acceptable_types(false, true) + " (docs/lidar.md)"}},
                                          {{"name", "If-None-Match"}, {"in", "header"}, {"schema", {{"type", "string"}}}},
                                          {{"name", "X-Request-ID"}, {"in", "header"}, {"schema", {{"type", "string"}}}}})},
              {"requestBody",
               {{"required", true}, {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Scene"}}}}}}}}},
              {"responses",
               {{"200",
                 {{"description",
                   "The frame. Server-Timing holds parse, plan, queue, grow (desc: tree cache hit, miss or shared), pose, upload, "
                   "render, readback, other (the worker's time beyond those: with several views, every view but the last drawn), "
                   "encode and total (from the request's arrival to the answer ready; the phases before it add up to it); "
                   "X-Sylva-Frame-Ms and X-Sylva-FPS the frame time; X-Sylva-Stand the stand as planted (JSON: area_ha, "
                   "stems_per_ha, leaf_area_m2, leaf_area_index, and per species trees, suppressed, height_m, leaf_area_m2). "
                   "A scene with lidar: its scan "
                   "(LAS 1.4, PLY or the tar of 000000.las, 000000.json with every tree's truth and the canopy rasters 000000.chm.tif, "
                   ".dsm.tif, .dtm.tif), Server-Timing parse, plan, queue, grow, "
                   "pose, scan, other, encode, total, and X-Sylva-Points, X-Sylva-Pulses and X-Sylva-Rays."},
                  {"content", render_content()}}},
                {"304", {{"description", "Not modified (If-None-Match matched the ETag)"}}}}}}}}},
          {"/healthz", {{"get", {{"summary", "Liveness"}, {"operationId", "healthz"}, {"responses", {{"200", text_ok}}}}}}},
          {"/readyz",
           {{"get",
             {{"summary", "Readiness: device up, pipelines warm, not draining"},
              {"operationId", "readyz"},
              {"responses", {{"200", text_ok}, {"503", error_response("Not ready")}}}}}}},
          {"/metrics",
           {{"get",
             {{"summary", "Prometheus metrics"},
              {"operationId", "metrics"},
              {"responses",
               {{"200",
                 {{"description", "Prometheus text format"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}}}}}}}},
          {"/openapi.json",
           {{"get",
             {{"summary", "This document"},
              {"operationId", "openapi"},
              {"responses",
               {{"200", {{"description", "OpenAPI 3.1"}, {"content", {{"application/json", {{"schema", {{"type", "object"}}}}}}}}}}}}}}},
          {"/",
           {{"get",
             {{"summary", "Index page"},
              {"operationId", "index"},
              {"responses", {{"200", {{"description", "HTML"}, {"content", {{"text/html", {{"schema", {{"type", "string"}}}}}}}}}}}}}}}}},
        {"components",
         {{"schemas",
           {{"Scene", scene},
            {"Error",
             {{"type", "object"},
              {"required", {"error"}},
              {"properties",
               {{"error",
                 {{"type", "object"},
                  {"required", {"code", "message", "field"}},
                  {"properties",
                   {{"code", {{"type", "string"}}},
                    {"message", {{"type", "string"}}},
                    {"field", {{"type", {"string", "null"}}, {"description", "JSON pointer of the offending field"}}}}}}}}}}},
            {"RenderResult",
             {{"type", "object"},
              {"properties",
               {{"image", {{"type", "object"}, {"properties", {{"content_type", {{"type", "string"}}}, {"base64", {{"type", "string"}}}}}}},
                {"metrics", {{"type", "object"}}}}}}}}},
          {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
    doc["paths"]["/v1/render"]["post"]["responses"].update(with_post_errors("Valid JSON, invalid scene: the field and what is allowed"));
    doc["paths"]["/v1/export"]["post"] = {
        {"summary", "Export a scene's forest as glTF 2.0 binary"},
        {"operationId", "export"},
        {"description",
         "The scene's forest as glTF 2.0 (output.format glb, output.gltf; docs/gltf.md): trees that share growth and the leaf "
         "clouds placed with EXT_mesh_gpu_instancing (output.gltf.flat: a node a tree instead), bark and leaf textures, PBR "
         "materials, the terrain, the first camera and the sun (KHR_lights_punctual); with output.frames > 1 the wind as skins "
         "and animation channels for the trees nearest the camera. Per-tree truth in the nodes' extras. A file estimated over "
         "output.gltf.max_mb is refused before it is made."},
        {"security", json::array({json::object(), {{"bearer", json::array()}}})},
        {"requestBody", {{"required", true}, {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/Scene"}}}}}}}}},
        {"responses",
         {{"200",
           {{"description",
             "The forest. Server-Timing holds parse, plan, queue, grow, pose, build, other, encode, total; X-Sylva-Trees, X-Sylva-Nodes "
             "and "
             "X-Sylva-Animated-Trees what it holds."},
            {"content", {{"model/gltf-binary", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}}},
          {"304", {{"description", "Not modified (If-None-Match matched the ETag)"}}}}}};
    doc["paths"]["/v1/export"]["post"]["responses"].update(with_post_errors("Valid JSON, invalid scene: the field and what is allowed"));
    if (!benchmark_request.is_null() && !benchmark_report.is_null()) {
        auto strip = [](json j) {
            j.erase("$schema");
            j.erase("$id");
            return j;
        };
        doc["components"]["schemas"]["BenchmarkRequest"] = strip(benchmark_request);
        doc["components"]["schemas"]["BenchmarkReport"] = strip(benchmark_report);
        if (!still_report.is_null()) doc["components"]["schemas"]["StillBenchmarkReport"] = strip(still_report);
        json report_schema = {{"$ref", "#/components/schemas/BenchmarkReport"}};
        if (!still_report.is_null())
            report_schema = {{"oneOf", json::array({report_schema, {{"$ref", "#/components/schemas/StillBenchmarkReport"}}})}};
        doc["paths"]["/v1/benchmark"] = {
            {"post",
             {{"summary", "Measure FPS against tree count on this service's device (the paper's table)"},
              {"description",
               "One job in the render queue; its time budget is capped by serve --bench-max-seconds (default 60 s). "
               "Rows not started within the budget are reported as not reached. With \"still\": true, the still "
               "benchmark instead: a still request's cost end to end and by phase (StillBenchmarkReport)."},
              {"operationId", "benchmark"},
              {"security", json::array({json::object(), {{"bearer", json::array()}}})},
              {"parameters", json::array({{{"name", "Accept"},
                                           {"in", "header"},
                                           {"schema", {{"type", "string"}}},
                                           {"description", "application/json (default), text/markdown or image/svg+xml"}}})},
              {"requestBody",
               {{"required", false},
                {"content", {{"application/json", {{"schema", {{"$ref", "#/components/schemas/BenchmarkRequest"}}}}}}}}},
              {"responses",
               {{"200",
                 {{"description", "The report"},
                  {"content",
                   {{"application/json", {{"schema", report_schema}}},
                    {"text/markdown", {{"schema", {{"type", "string"}}}}},
                    {"image/svg+xml", {{"schema", {{"type", "string"}}}}}}}}}}}}}};
        doc["paths"]["/v1/benchmark"]["post"]["responses"].update(
            with_post_errors("A field out of range (or a time budget over the cap): the field and what is allowed"));
    }
    if (!job_schema.is_null()) add_job_paths(doc, job_schema);
    return doc;
}

json scene_schema_from_openapi(const json& document) {
    json scene = document.at("components").at("schemas").at("Scene");
    rewrite_refs(scene, kEmbedded, kLocal);
    return scene;
}

}  // namespace sylva::api
