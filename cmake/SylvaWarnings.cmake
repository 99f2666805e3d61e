# sylva_target_defaults(<target> [MODEL] [VULKAN])
# Warnings on for every Sylva target. MODEL marks code whose floating-point results must be
# identical on every machine (growth, posing): no fused multiply-add contraction there.
function(sylva_target_defaults target)
  cmake_parse_arguments(ARG "MODEL;VULKAN" "" "" ${ARGN})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  if(SYLVA_WERROR)
    # GCC 12 reports a false -Wrestrict inside libstdc++'s std::string operator+ at -O3
    # (GCC bug 105329); it stays a warning, everything else is an error.
    target_compile_options(${target} PRIVATE -Werror -Wno-error=restrict)
  endif()
  if(ARG_VULKAN)
    # Vulkan structs are written `VkXInfo x{VK_STRUCTURE_TYPE_X};`: the language zeroes the
    # other members, which is exactly what is meant.
    target_compile_options(${target} PRIVATE -Wno-missing-field-initializers)
  endif()
  if(ARG_MODEL)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
endfunction()
