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

add_subdirectory(unit)
add_subdirectory(render)
add_subdirectory(server)
add_subdirectory(deploy)
add_subdirectory(e2e)
add_subdirectory(reliability)
