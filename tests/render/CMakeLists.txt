# Render tests: lavapipe (or the device in $SYLVA_DEVICE), Vulkan validation layers on; any
# validation warning or error fails the test. Label "render".
add_executable(sylva_render_tests render_support.cpp test_render.cpp test_exr.cpp test_batching.cpp test_animation_render.cpp test_tessellation_render.cpp test_bark_render.cpp test_foliage_render.cpp test_lighting_render.cpp test_benchmark.cpp test_ground_truth.cpp test_forest_scale.cpp test_projection_render.cpp test_crown_render.cpp test_season_render.cpp test_terrain_render.cpp test_lidar.cpp)
target_link_libraries(sylva_render_tests PRIVATE sylva::render sylva::bench sylva::image sylva::scene sylva::lidar sylva::api GTest::gtest_main)
pkg_check_modules(OIIO_TEST REQUIRED IMPORTED_TARGET OpenImageIO)
target_link_libraries(sylva_render_tests PRIVATE PkgConfig::OIIO_TEST)
target_compile_definitions(sylva_render_tests PRIVATE SYLVA_TEST_ASSETS="${SYLVA_ASSETS_DIR}"
  SYLVA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden" SYLVA_RENDER_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
sylva_target_defaults(sylva_render_tests)
sylva_gtest(sylva_render_tests render SHARDS 4)

# No Vulkan driver at all, or no device of the name asked: a clear error and exit status 1,
# not a crash (tests/expect_failure.cmake checks the status and the message both).
add_test(NAME cli_without_vulkan_device
  COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=1 "-DEXPECT_OUTPUT=sylva: no Vulkan device: the Vulkan loader found no driver"
          -P ${PROJECT_SOURCE_DIR}/tests/expect_failure.cmake --
          $<TARGET_FILE:sylva> render ${SYLVA_ASSETS_DIR}/scenes/default.json -o ${CMAKE_CURRENT_BINARY_DIR}/none.png)
set_tests_properties(cli_without_vulkan_device PROPERTIES LABELS render
  ENVIRONMENT "VK_ICD_FILENAMES=/nonexistent/icd.json;VK_DRIVER_FILES=/nonexistent/icd.json")
add_test(NAME cli_unknown_device
  COMMAND ${CMAKE_COMMAND} -DEXPECT_RC=1 "-DEXPECT_OUTPUT=no Vulkan device matches 'no-such-gpu' \\(devices: 0: "
          -P ${PROJECT_SOURCE_DIR}/tests/expect_failure.cmake --
          $<TARGET_FILE:sylva> render ${SYLVA_ASSETS_DIR}/scenes/default.json --device no-such-gpu -o ${CMAKE_CURRENT_BINARY_DIR}/none.png)
set_tests_properties(cli_unknown_device PROPERTIES LABELS render)
add_test(NAME cli_renders_every_example_scene
  COMMAND ${CMAKE_COMMAND} -DSYLVA=$<TARGET_FILE:sylva> -DSCENES=${SYLVA_ASSETS_DIR}/scenes
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/examples -P ${CMAKE_CURRENT_SOURCE_DIR}/render_examples.cmake)
set_tests_properties(cli_renders_every_example_scene PROPERTIES LABELS render)

# Every output format decoded by independent readers (Pillow, OpenImageIO's Python module)
# and compared with the 8-bit frame (tests/render/check_formats.py). Debian's python3: the
# packages python3-pil and python3-openimageio are installed for it, not for another
# python3 that may come first on PATH.
find_program(SYLVA_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME formats_decode_with_independent_readers
  COMMAND ${SYLVA_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_formats.py $<TARGET_FILE:sylva> ${CMAKE_CURRENT_BINARY_DIR}/formats)
set_tests_properties(formats_decode_with_independent_readers PROPERTIES LABELS render TIMEOUT 300)

# The training-data bundle read by Python's tarfile, Pillow and OpenImageIO (check_bundle.py).
add_test(NAME bundle_decodes_with_independent_readers
  COMMAND ${SYLVA_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_bundle.py $<TARGET_FILE:sylva> ${CMAKE_CURRENT_BINARY_DIR}/bundle)
set_tests_properties(bundle_decodes_with_independent_readers PROPERTIES LABELS render TIMEOUT 300)

# `sylva batch`: one process against four Indexed-Job parts (byte for byte), the shards'
# contents, resuming after a kill and a damaged shard, refusals (check_batch.py).
add_test(NAME batch_shards_resume_and_parts
  COMMAND ${SYLVA_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_batch.py $<TARGET_FILE:sylva> ${CMAKE_CURRENT_BINARY_DIR}/batch)
set_tests_properties(batch_shards_resume_and_parts PROPERTIES LABELS render TIMEOUT 600)

# A LiDAR scan's LAS and PLY files decoded by readers we did not write: copc.js and three.js's
# PLYLoader from npm (tests/lidar/reader, installed by deploy/setup.sh), compared point by point.
find_program(SYLVA_NODE node REQUIRED)
add_test(NAME lidar_files_open_in_independent_readers
  COMMAND ${SYLVA_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tests/lidar/check_scan_files.py $<TARGET_FILE:sylva> ${CMAKE_CURRENT_BINARY_DIR}/lidar)
set_tests_properties(lidar_files_open_in_independent_readers PROPERTIES LABELS render TIMEOUT 300)

# The whole-forest glTF export (1, 100 and 10 000 trees; instanced and flat, still and
# animated) opened by tools we did not write: the Khronos glTF validator and three.js's
# GLTFLoader in headless Chromium (npm, tests/gltf/reader, installed by deploy/setup.sh), its
# tree silhouette against Sylva's own frame (IoU), and Blender's glTF importer in batch mode
# (tests/gltf/check_export.py). Skipped (77) when Chromium, chromedriver, Selenium, Blender or
# the npm packages are missing, except with SYLVA_REQUIRE_TOOLS.
add_test(NAME gltf_export_opens_in_independent_tools
  COMMAND ${SYLVA_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tests/gltf/check_export.py $<TARGET_FILE:sylva> ${CMAKE_CURRENT_BINARY_DIR}/gltf)
set_tests_properties(gltf_export_opens_in_independent_tools PROPERTIES LABELS render TIMEOUT 600)
sylva_tool_test(gltf_export_opens_in_independent_tools)
