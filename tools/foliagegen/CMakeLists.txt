# sylva-foliagegen: writes the leaf cloud and the leaf texture (assets/foliage/).
pkg_check_modules(OIIO_FOLIAGEGEN REQUIRED IMPORTED_TARGET OpenImageIO)
add_executable(sylva-foliagegen main.cpp)
target_link_libraries(sylva-foliagegen PRIVATE sylva::texture nlohmann_json::nlohmann_json PkgConfig::OIIO_FOLIAGEGEN)
sylva_target_defaults(sylva-foliagegen MODEL)
