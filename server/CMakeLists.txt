# The `sylva` executable: subcommands over the plain functions of the libraries.
add_library(sylva_app STATIC cli/assets.cpp cli/commands.cpp cli/render_command.cpp)
target_include_directories(sylva_app PUBLIC cli)
target_link_libraries(sylva_app PUBLIC sylva::model sylva::scene sylva::render sylva::image PRIVATE spdlog::spdlog)
target_compile_definitions(sylva_app PRIVATE SYLVA_DEFAULT_ASSETS_DIR="${SYLVA_ASSETS_DIR}"
  PUBLIC SYLVA_VERSION="${PROJECT_VERSION}")
sylva_target_defaults(sylva_app)

add_executable(sylva cli/main.cpp)
target_link_libraries(sylva PRIVATE sylva_app CLI11::CLI11 spdlog::spdlog)
sylva_target_defaults(sylva)
install(TARGETS sylva RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/assets/ DESTINATION share/sylva/assets)
