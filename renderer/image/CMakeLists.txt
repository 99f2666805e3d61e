# sylva_image: encodes rendered frames in memory — PNG (libdeflate; 8-bit sRGB RGB), JPEG
# (libjpeg-turbo), WebP (libwebp), EXR (OpenEXR; half RGBA + Z + id) and GIF (OpenImageIO) — and
# loads the image assets with OpenImageIO.
# Debian's OpenImageIO CMake package also requires the command-line tools; pkg-config does not.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
add_library(sylva_image STATIC src/encode.cpp src/assets.cpp src/png.cpp src/lossy.cpp src/exr.cpp src/bundle.cpp src/output.cpp src/scan_files.cpp)
add_library(sylva::image ALIAS sylva_image)
target_include_directories(sylva_image PUBLIC include)
target_link_libraries(sylva_image PUBLIC sylva::frame sylva::model sylva::texture
  PRIVATE PkgConfig::OIIO PkgConfig::LIBDEFLATE PkgConfig::TURBOJPEG PkgConfig::WEBP PkgConfig::OPENEXR)
target_compile_definitions(sylva_image PRIVATE SYLVA_VERSION="${PROJECT_VERSION}")
sylva_target_defaults(sylva_image)
