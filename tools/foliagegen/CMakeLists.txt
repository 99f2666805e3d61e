# sylva-foliagegen: writes the leaf cloud, the leaf texture and the shoot textures of the
# temperate European species (needles, pine, larch, birch, oak, maple, heart, beech) into
# assets/foliage/.
pkg_check_modules(OIIO_FOLIAGEGEN REQUIRED IMPORTED_TARGET OpenImageIO)
add_executable(sylva-foliagegen main.cpp)
target_link_libraries(sylva-foliagegen PRIVATE sylva::texture nlohmann_json::nlohmann_json PkgConfig::OIIO_FOLIAGEGEN)
sylva_target_defaults(sylva-foliagegen MODEL)
