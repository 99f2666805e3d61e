# Unit tests: no GPU, no network. Label "fast": the suite a developer runs on every change.
add_executable(sylva_unit_tests
  test_support.cpp
  fake_renderer.cpp
  test_prng.cpp
  test_element_set.cpp
  test_element_rules.cpp
  test_rule_set.cpp
  test_season.cpp
  test_growth.cpp
  test_foliage.cpp
  test_forest.cpp
  test_export.cpp
  test_scene.cpp
  test_daylight.cpp
  test_terrain.cpp
  test_lidar.cpp
  test_gltf_export.cpp
  test_undergrowth.cpp
  test_camera.cpp
  test_output.cpp
  test_crown_silhouette.cpp
  test_api.cpp
  test_animation.cpp
  test_tessellation.cpp
  test_texture.cpp
  test_frame.cpp
  test_render_service.cpp
  test_forest_cache.cpp
  test_shadow.cpp
  test_species.cpp
  test_batch_job.cpp
  test_job_store.cpp
)
# sylva_http for the route table (test_api.cpp: metric labels, the OpenAPI document's operations).
target_link_libraries(sylva_unit_tests PRIVATE sylva::model sylva::scene sylva::frame sylva::api sylva_http sylva::batch sylva::image sylva::texture sylva_elementgen
  assimp::assimp nlohmann_json::nlohmann_json GTest::gtest_main)
pkg_check_modules(OIIO_UNIT_TEST REQUIRED IMPORTED_TARGET OpenImageIO)
target_link_libraries(sylva_unit_tests PRIVATE PkgConfig::OIIO_UNIT_TEST)  # test_terrain.cpp writes height maps
target_compile_definitions(sylva_unit_tests PRIVATE SYLVA_TEST_ASSETS="${SYLVA_ASSETS_DIR}")
# test_gltf_export.cpp reads the files back with TinyGLTF's loader (its images through stb).
find_package(TinyGLTF REQUIRED)
target_link_libraries(sylva_unit_tests PRIVATE sylva::gltf TinyGLTF::TinyGLTF)
target_include_directories(sylva_unit_tests PRIVATE ${STB_IMAGE_WRITE_DIR})
sylva_target_defaults(sylva_unit_tests)
sylva_gtest(sylva_unit_tests fast)

# The committed element set must be exactly what the generator makes today.
add_test(NAME elements_are_generated
  COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:sylva-elementgen>
          -DCOMMITTED=${SYLVA_ASSETS_DIR}/elements -DWORK=${CMAKE_CURRENT_BINARY_DIR}/elementgen-check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)
set_tests_properties(elements_are_generated PROPERTIES LABELS fast)

# docs/scene.md is generated from the schema file and must be current.
add_test(NAME scene_docs_are_current
  COMMAND ${CMAKE_COMMAND} -DSYLVA=$<TARGET_FILE:sylva> "-DARGS=schema;--markdown" -DDOC=${PROJECT_SOURCE_DIR}/docs/scene.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scene.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_doc.cmake)
set_tests_properties(scene_docs_are_current PROPERTIES LABELS fast)
add_test(NAME species_docs_are_current
  COMMAND ${CMAKE_COMMAND} -DSYLVA=$<TARGET_FILE:sylva> "-DARGS=--assets;${SYLVA_ASSETS_DIR};species;--markdown"
          -DDOC=${PROJECT_SOURCE_DIR}/docs/species.md -DOUT=${CMAKE_CURRENT_BINARY_DIR}/species.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_doc.cmake)
set_tests_properties(species_docs_are_current PROPERTIES LABELS fast)

add_executable(sylva_pose_alloc_test test_pose_alloc.cpp test_support.cpp)
target_link_libraries(sylva_pose_alloc_test PRIVATE sylva::model GTest::gtest_main)
target_compile_definitions(sylva_pose_alloc_test PRIVATE SYLVA_TEST_ASSETS="${SYLVA_ASSETS_DIR}")
sylva_target_defaults(sylva_pose_alloc_test)
sylva_gtest(sylva_pose_alloc_test fast)

# The committed bark exemplars must be exactly what the generator makes today.
add_test(NAME bark_exemplars_are_generated
  COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:sylva-barkgen>
          -DCOMMITTED=${SYLVA_ASSETS_DIR}/bark -DWORK=${CMAKE_CURRENT_BINARY_DIR}/barkgen-check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)
set_tests_properties(bark_exemplars_are_generated PROPERTIES LABELS fast)
add_test(NAME foliage_is_generated
  COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:sylva-foliagegen>
          -DCOMMITTED=${SYLVA_ASSETS_DIR}/foliage -DWORK=${CMAKE_CURRENT_BINARY_DIR}/foliagegen-check
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)
set_tests_properties(foliage_is_generated PROPERTIES LABELS fast)

# docs/job.md, the batch job file's reference, likewise from schema/job.schema.json.
add_test(NAME job_docs_are_current
  COMMAND ${CMAKE_COMMAND} -DSYLVA=$<TARGET_FILE:sylva> "-DARGS=schema;--job;--markdown" -DDOC=${PROJECT_SOURCE_DIR}/docs/job.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/job.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_doc.cmake)
set_tests_properties(job_docs_are_current PROPERTIES LABELS fast)

# The CLI's commands load the whole asset set (bark through OpenImageIO, whose many shared
# libraries take ~0.3 s to load): their own executable, so the other unit tests start fast.
add_executable(sylva_cli_tests test_cli.cpp test_support.cpp)
target_link_libraries(sylva_cli_tests PRIVATE sylva_app GTest::gtest_main)
target_compile_definitions(sylva_cli_tests PRIVATE SYLVA_TEST_ASSETS="${SYLVA_ASSETS_DIR}")
sylva_target_defaults(sylva_cli_tests)
sylva_gtest(sylva_cli_tests fast)

# The README's benchmark numbers are what docs/benchmark/*.json hold, measured on exactly the
# renderer/, shaders/ and assets/ trees of this checkout (git tree hashes; tools/bench/publish.sh),
# and the freshness check itself on reports that name other trees.
find_program(SYLVA_DOCS_PYTHON python3 REQUIRED)
add_test(NAME benchmark_docs_are_current
  COMMAND ${SYLVA_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/bench/benchmark_docs.py --check)
add_test(NAME benchmark_docs_self_test
  COMMAND ${SYLVA_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/bench/benchmark_docs.py --self-test)
set_tests_properties(benchmark_docs_are_current benchmark_docs_self_test PROPERTIES LABELS fast)
add_test(NAME docs_images_are_current COMMAND ${SYLVA_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/pictures/make.py --check)
add_test(NAME docs_images_self_test COMMAND ${SYLVA_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/pictures/make.py --self-test)
set_tests_properties(docs_images_are_current docs_images_self_test PROPERTIES LABELS fast)
