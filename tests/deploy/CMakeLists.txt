# Deploy tests (label "deploy"): the container image's recipe against the README, the
# Kubernetes manifests and the proxy config (static, also "fast"), and a smoke test of the
# installed binary run the way the container runs it (root only; it makes its own user).
find_program(SYLVA_DEPLOY_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with python3-yaml
if(NOT SYLVA_DEPLOY_PYTHON)
  find_program(SYLVA_DEPLOY_PYTHON python3 REQUIRED)
endif()
set(deploy_dir ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME deploy_dockerfile_matches_readme
  COMMAND ${SYLVA_DEPLOY_PYTHON} ${deploy_dir}/check_dockerfile.py $<TARGET_FILE:sylva>)
add_test(NAME deploy_manifests COMMAND ${SYLVA_DEPLOY_PYTHON} ${deploy_dir}/check_manifests.py)
add_test(NAME deploy_nginx_config COMMAND bash ${deploy_dir}/check_nginx.sh)
set_tests_properties(deploy_dockerfile_matches_readme deploy_manifests deploy_nginx_config
  PROPERTIES LABELS "deploy;fast" TIMEOUT 60)
sylva_tool_test(deploy_dockerfile_matches_readme deploy_manifests deploy_nginx_config)

# The smoke test runs what `cmake --install` lays out, as the image's runtime stage holds it.
set(deploy_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME deploy_install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${deploy_prefix} --strip)
set_tests_properties(deploy_install PROPERTIES LABELS deploy FIXTURES_SETUP deploy_prefix TIMEOUT 60)
add_test(NAME deploy_container_smoke COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/smoke-test.sh ${deploy_prefix})
# 77 here means "not root" (the test makes its own user), not a missing tool.
set_tests_properties(deploy_container_smoke PROPERTIES LABELS deploy FIXTURES_REQUIRED deploy_prefix
  TIMEOUT 150 SKIP_RETURN_CODE 77)
