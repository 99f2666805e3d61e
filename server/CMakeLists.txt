# sylva_batch: batch jobs (schema/job.schema.json, embedded): parsing and validation, the
# enumeration of frames, WebDataset shards with records and a manifest, resumable parts.
sylva_embed_text(job_schema_cpp kJobSchemaText ${PROJECT_SOURCE_DIR}/schema/job.schema.json)
add_library(sylva_batch STATIC batch/src/job.cpp batch/src/shards.cpp ${job_schema_cpp})
add_library(sylva::batch ALIAS sylva_batch)
target_include_directories(sylva_batch PUBLIC batch/include)
target_link_libraries(sylva_batch PUBLIC sylva::scene sylva::image nlohmann_json::nlohmann_json PRIVATE PkgConfig::XXHASH)
sylva_target_defaults(sylva_batch)

# sylva_api: the service's plain functions (negotiation, ETags, errors, metrics, OpenAPI,
# the render queue over render::Renderer) — no HTTP library and no Vulkan in here,
# unit-tested directly (the queue with a fake renderer).
add_library(sylva_api STATIC api/src/errors.cpp api/src/negotiate.cpp api/src/etag.cpp api/src/util.cpp
  api/src/metrics.cpp api/src/render_service.cpp api/src/openapi.cpp api/src/job_store.cpp api/src/job_estimate.cpp
  api/src/job_persistence.cpp api/src/job_runner.cpp api/src/species.cpp)
add_library(sylva::api ALIAS sylva_api)
target_include_directories(sylva_api PUBLIC api/include)
target_link_libraries(sylva_api PUBLIC sylva::frame sylva::model sylva::scene sylva::batch PRIVATE sylva::image nlohmann_json::nlohmann_json PkgConfig::XXHASH)
sylva_target_defaults(sylva_api)

# sylva_http: cpp-httplib wiring: the route table (http/routes.cpp), a file a route family, the
# server. Debian's cpp-httplib is a compiled library whose pkg-config flags define
# CPPHTTPLIB_*_SUPPORT macros that change its class layouts, so it is always linked through its
# pkg-config target.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The playground page at GET / (server/http/playground/), embedded in the binary.
sylva_embed_text(playground_html_cpp kPlaygroundHtml ${CMAKE_CURRENT_SOURCE_DIR}/http/playground/index.html)
sylva_embed_text(playground_js_cpp kPlaygroundJs ${CMAKE_CURRENT_SOURCE_DIR}/http/playground/playground.js)
sylva_embed_text(playground_css_cpp kPlaygroundCss ${CMAKE_CURRENT_SOURCE_DIR}/http/playground/playground.css)
add_library(sylva_http STATIC http/http_server.cpp http/routes.cpp http/route_support.cpp http/render_routes.cpp
  http/bench_routes.cpp http/job_routes.cpp http/service_routes.cpp ${playground_html_cpp} ${playground_js_cpp} ${playground_css_cpp})
target_include_directories(sylva_http PUBLIC http)
target_link_libraries(sylva_http PUBLIC sylva::api sylva::frame PkgConfig::HTTPLIB PRIVATE sylva::bench sylva::image spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(sylva_http PRIVATE SYLVA_VERSION="${PROJECT_VERSION}")
sylva_target_defaults(sylva_http)

# The `sylva` executable: subcommands over the plain functions of the libraries.
add_library(sylva_app STATIC app/allocator.cpp app/assets.cpp app/commands.cpp app/render_command.cpp app/serve_command.cpp app/bench_command.cpp app/batch_command.cpp app/batch_bench.cpp)
target_include_directories(sylva_app PUBLIC app)
target_link_libraries(sylva_app PUBLIC sylva::model sylva::scene sylva::render sylva::image sylva::bench sylva::batch sylva_http
  PRIVATE spdlog::spdlog)
target_compile_definitions(sylva_app PRIVATE SYLVA_DEFAULT_ASSETS_DIR="${SYLVA_ASSETS_DIR}"
  PUBLIC SYLVA_VERSION="${PROJECT_VERSION}")
sylva_target_defaults(sylva_app)

add_executable(sylva app/main.cpp)
target_link_libraries(sylva PRIVATE sylva_app CLI11::CLI11 spdlog::spdlog)
sylva_target_defaults(sylva)
install(TARGETS sylva RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/assets/ DESTINATION share/sylva/assets)
