# sylva_bench: the benchmark (FPS against tree count, phases, ablations, SSIM), the still
# benchmark (a request's cost end to end and by phase) and their reports (JSON, markdown, SVG). The CLI's `sylva bench` and POST /v1/benchmark call it.
sylva_embed_text(request_schema_cpp kBenchmarkRequestSchemaText ${PROJECT_SOURCE_DIR}/schema/benchmark-request.schema.json)
sylva_embed_text(report_schema_cpp kBenchmarkReportSchemaText ${PROJECT_SOURCE_DIR}/schema/benchmark.schema.json)
sylva_embed_text(still_schema_cpp kStillReportSchemaText ${PROJECT_SOURCE_DIR}/schema/still-benchmark.schema.json)
add_library(sylva_bench STATIC src/benchmark.cpp src/report.cpp src/still.cpp ${request_schema_cpp} ${report_schema_cpp} ${still_schema_cpp})
add_library(sylva::bench ALIAS sylva_bench)
target_include_directories(sylva_bench PUBLIC include)
target_link_libraries(sylva_bench PUBLIC sylva::frame sylva::model sylva::scene nlohmann_json::nlohmann_json PRIVATE sylva::image)
# The git revision, refreshed at every build.
set(revision_cpp ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
add_custom_target(sylva_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${revision_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/SylvaRevision.cmake
  BYPRODUCTS ${revision_cpp} COMMENT "git revision" VERBATIM)
target_sources(sylva_bench PRIVATE ${revision_cpp})
add_dependencies(sylva_bench sylva_revision)
set_source_files_properties(src/benchmark.cpp PROPERTIES COMPILE_DEFINITIONS "SYLVA_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
sylva_target_defaults(sylva_bench)
