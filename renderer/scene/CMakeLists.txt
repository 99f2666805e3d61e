# sylva_scene: the scene schema (schema/scene.schema.json, embedded), its validator and
# SceneSpec, forest building and the cache of grown forests. No Vulkan, no HTTP.
pkg_check_modules(OIIO_SCENE REQUIRED IMPORTED_TARGET OpenImageIO)
sylva_embed_text(schema_cpp kSceneSchemaText ${PROJECT_SOURCE_DIR}/schema/scene.schema.json)
add_library(sylva_scene STATIC src/json_schema.cpp src/scene.cpp src/output_format.cpp src/forest_builder.cpp src/camera.cpp src/species_survey.cpp src/forest_cache.cpp src/schema_docs.cpp src/daylight.cpp src/terrain_map.cpp ${schema_cpp})
add_library(sylva::scene ALIAS sylva_scene)
target_include_directories(sylva_scene PUBLIC include)
target_link_libraries(sylva_scene PUBLIC sylva::model nlohmann_json::nlohmann_json PRIVATE PkgConfig::XXHASH PkgConfig::OIIO_SCENE OpenMP::OpenMP_CXX)
sylva_target_defaults(sylva_scene MODEL)
