# sylva-barkgen: writes the procedural bark exemplars (assets/bark/) and, on request, an
# atlas of the Wang tiles synthesized from one of them.
pkg_check_modules(OIIO_BARKGEN REQUIRED IMPORTED_TARGET OpenImageIO)
add_executable(sylva-barkgen main.cpp)
target_link_libraries(sylva-barkgen PRIVATE sylva::texture PkgConfig::OIIO_BARKGEN)
sylva_target_defaults(sylva-barkgen)
