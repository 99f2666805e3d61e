# End-to-end test of the playground page (label "e2e"): the real `sylva serve` on an
# ephemeral port, the page in headless Chromium driven by chromedriver through Selenium
# (Debian's chromium, chromium-driver and python3-selenium; skipped when one is missing).
find_program(SYLVA_E2E_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with python3-selenium
if(NOT SYLVA_E2E_PYTHON)
  find_program(SYLVA_E2E_PYTHON python3 REQUIRED)
endif()

add_test(NAME e2e_playground
  COMMAND ${SYLVA_E2E_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_playground.py
    --sylva $<TARGET_FILE:sylva> --assets ${SYLVA_ASSETS_DIR} --schema ${PROJECT_SOURCE_DIR}/schema/scene.schema.json
    --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
set_tests_properties(e2e_playground PROPERTIES LABELS e2e TIMEOUT 300)
sylva_tool_test(e2e_playground)
