# sylva_embed_text(<out_var> <symbol> <file>): a .cpp defining
#   extern const unsigned char <symbol>[];   (the file's bytes, NUL-terminated)
# regenerated whenever the file changes.
function(sylva_embed_text out_var symbol file)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} content HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${content}")
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cpp)
  file(WRITE ${out}.tmp "// Generated from ${file}\nextern const unsigned char ${symbol}[];\nconst unsigned char ${symbol}[] = {${bytes}0x00};\n")
  file(COPY_FILE ${out}.tmp ${out} ONLY_IF_DIFFERENT)
  set(${out_var} ${out} PARENT_SCOPE)
endfunction()
