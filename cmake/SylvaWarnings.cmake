# sylva_target_defaults(<target> [MODEL])
# Warnings on for every Sylva target. MODEL marks code whose floating-point results must be
# identical on every machine (growth, posing): no fused multiply-add contraction there.
function(sylva_target_defaults target)
  cmake_parse_arguments(ARG "MODEL" "" "" ${ARGN})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  if(SYLVA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ARG_MODEL)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
endfunction()
