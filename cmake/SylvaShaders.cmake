# sylva_add_shader(<target> <symbol> <source> [DEFINES d1 d2 ...])
# Compiles a GLSL stage with glslangValidator, validates it with spirv-val, and embeds the
# SPIR-V in <target> as `alignas(4) const unsigned char <symbol>[]` plus `<symbol>_size`.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

function(sylva_add_shader target symbol source)
  cmake_parse_arguments(ARG "" "" "DEFINES" ${ARGN})
  set(src ${PROJECT_SOURCE_DIR}/shaders/${source})
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/shaders/${symbol}.spv)
  set(cpp ${CMAKE_CURRENT_BINARY_DIR}/shaders/${symbol}.cpp)
  set(defs)
  foreach(d IN LISTS ARG_DEFINES)
    list(APPEND defs -D${d})
  endforeach()
  file(GLOB includes ${PROJECT_SOURCE_DIR}/shaders/include/*.glsl ${PROJECT_SOURCE_DIR}/shaders/include/*.h)
  add_custom_command(
    OUTPUT ${cpp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/shaders
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 ${defs} -o ${spv} ${src}
    COMMAND ${SPIRV_VAL} --target-env vulkan1.1 ${spv}
    COMMAND ${CMAKE_COMMAND} -DSPV=${spv} -DCPP=${cpp} -DSYMBOL=${symbol} -P ${PROJECT_SOURCE_DIR}/cmake/SylvaEmbedSpirv.cmake
    DEPENDS ${src} ${includes} ${PROJECT_SOURCE_DIR}/cmake/SylvaEmbedSpirv.cmake
    COMMENT "Compiling shader ${source} -> ${symbol}"
    VERBATIM)
  target_sources(${target} PRIVATE ${cpp})
endfunction()
