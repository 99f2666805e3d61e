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

# The module graph of CONTRIBUTING.md: what each target's sources include and its CMake files
# link (tools/check/module_graph.py), and the checker itself on fake trees.
find_program(SYLVA_CHECK_PYTHON python3 REQUIRED)
add_test(NAME module_graph
  COMMAND ${SYLVA_CHECK_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check/module_graph.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME module_graph_self_test
  COMMAND ${SYLVA_CHECK_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check/module_graph.py --self-test)
set_tests_properties(module_graph module_graph_self_test PROPERTIES LABELS fast)

add_subdirectory(unit)
add_subdirectory(render)
add_subdirectory(server)
add_subdirectory(deploy)
add_subdirectory(e2e)
add_subdirectory(reliability)
