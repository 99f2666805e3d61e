# sylva_image: encodes rendered frames (PNG 8-bit sRGB, EXR half RGBA + Z + id) with
# OpenImageIO, in memory.
# Debian's OpenImageIO CMake package also requires the command-line tools; pkg-config does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
add_library(sylva_image STATIC src/encode.cpp)
add_library(sylva::image ALIAS sylva_image)
target_include_directories(sylva_image PUBLIC include)
target_link_libraries(sylva_image PUBLIC sylva::frame sylva::model sylva::texture PRIVATE PkgConfig::OIIO)
sylva_target_defaults(sylva_image)
