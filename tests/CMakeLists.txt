# A test that exits 77 when a tool it needs is missing is skipped, except with
# SYLVA_REQUIRE_TOOLS (on in the release preset: the test command installs every tool),
# where 77 is a failure and the test sees SYLVA_REQUIRE_TOOLS=1.
function(sylva_tool_test)
  foreach(name IN LISTS ARGN)
    if(SYLVA_REQUIRE_TOOLS)
      set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT SYLVA_REQUIRE_TOOLS=1)
    else()
      set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
    endif()
  endforeach()
endfunction()

# sylva_gtest(<target> <label> [SHARDS n [ALONE test...]]): a GoogleTest binary's tests in
# ctest. Release and debug trees register each test (a process a test, run in parallel, named
# in a failure); with SYLVA_TEST_PER_SUITE (the sanitizer trees) the binary is one ctest test,
# label "suite" too: under ASan or TSan a process's start-up (the sanitizer runtime,
# OpenImageIO's and the Vulkan loader's libraries) costs more than most unit tests, and one
# process runs them all.
# SHARDS n (every tree): n ctest tests <target>_shard_<k>, each one process running every
# n-th test (GoogleTest's GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX), label "shard" too. For
# binaries whose tests share one costly environment made once a process — the render tests'
# Vulkan context with validation layers and renderer, the server tests' server — most of a
# test's time when it runs alone (3.5–4.5 s), so it is made n times instead of once a test.
# A failure's output names the test; one test alone: the binary with --gtest_filter. The
# ALONE tests are left out of the shards and registered one a process (a test that measures
# wall time, made RUN_SERIAL by the directory's test include file).
include(GoogleTest)
option(SYLVA_TEST_PER_SUITE "One ctest test a GoogleTest binary (sanitizer trees)" OFF)
function(sylva_gtest target label)
  cmake_parse_arguments(SYLVA_GTEST "" "SHARDS" "ALONE" ${ARGN})
  if(SYLVA_GTEST_SHARDS)
    set(labels "${label};shard")
    if(SYLVA_TEST_PER_SUITE)
      list(APPEND labels suite)
    endif()
    set(filter "")
    if(SYLVA_GTEST_ALONE)
      list(JOIN SYLVA_GTEST_ALONE ":" alone)
      set(filter "--gtest_filter=-${alone}")
      gtest_discover_tests(${target} TEST_FILTER ${alone} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
    endif()
    math(EXPR last "${SYLVA_GTEST_SHARDS} - 1")
    foreach(k RANGE ${last})
      add_test(NAME ${target}_shard_${k} COMMAND ${target} --gtest_brief=1 ${filter})
      set_tests_properties(${target}_shard_${k} PROPERTIES LABELS "${labels}"
        ENVIRONMENT "GTEST_TOTAL_SHARDS=${SYLVA_GTEST_SHARDS};GTEST_SHARD_INDEX=${k}")
    endforeach()
  elseif(SYLVA_TEST_PER_SUITE)
    add_test(NAME ${target} COMMAND ${target} --gtest_brief=1)
    set_tests_properties(${target} PROPERTIES LABELS "${label};suite")
  else()
    gtest_discover_tests(${target} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The module graph of CONTRIBUTING.md: what each target's sources include and its CMake files
# link (tools/check/module_graph.py), and the checker itself on fake trees.
find_program(SYLVA_CHECK_PYTHON python3 REQUIRED)
add_test(NAME module_graph
  COMMAND ${SYLVA_CHECK_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check/module_graph.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME module_graph_self_test
  COMMAND ${SYLVA_CHECK_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check/module_graph.py --self-test)
set_tests_properties(module_graph module_graph_self_test PROPERTIES LABELS fast)
# The C++ sources as .clang-format formats them (clang-format 14, Debian 12's).
find_program(SYLVA_CLANG_FORMAT clang-format REQUIRED)
add_test(NAME sources_are_formatted
  COMMAND ${SYLVA_CHECK_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check/formatted.py --root ${PROJECT_SOURCE_DIR} --clang-format ${SYLVA_CLANG_FORMAT})
set_tests_properties(sources_are_formatted PROPERTIES LABELS fast)

add_subdirectory(unit)
add_subdirectory(render)
add_subdirectory(server)
add_subdirectory(deploy)
add_subdirectory(e2e)
add_subdirectory(reliability)
