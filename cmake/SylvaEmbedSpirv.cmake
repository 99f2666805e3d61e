# cmake -DSPV=in.spv -DCPP=out.cpp -DSYMBOL=name -P SylvaEmbedSpirv.cmake
file(READ ${SPV} content HEX)
string(LENGTH "${content}" hex_len)
math(EXPR size "${hex_len} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${content}")
file(WRITE ${CPP} "// Generated from ${SPV}\n#include <cstddef>\nextern const unsigned char ${SYMBOL}[];\nextern const std::size_t ${SYMBOL}_size;\nalignas(4) const unsigned char ${SYMBOL}[] = {${bytes}};\nconst std::size_t ${SYMBOL}_size = ${size};\n")
