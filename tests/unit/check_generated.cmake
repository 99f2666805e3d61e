# Regenerates the element set into WORK and compares it byte for byte with COMMITTED.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${GENERATOR} ${WORK} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sylva-elementgen failed: ${rc}")
endif()
file(GLOB generated RELATIVE ${WORK} ${WORK}/*)
foreach(f IN LISTS generated)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/${f} ${COMMITTED}/${f}
                  RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "assets/elements/${f} differs from what sylva-elementgen writes; "
                        "run: build/release/tools/elementgen/sylva-elementgen assets/elements")
  endif()
endforeach()
