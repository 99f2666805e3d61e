# sylva_texture: image quilting (Efros & Freeman 2001) and Wang tiles (Cohen et al. 2003)
# for procedural bark. No Vulkan.
add_library(sylva_texture STATIC src/quilting.cpp src/wang_tiles.cpp src/bark_exemplars.cpp src/tile_cache.cpp src/bark_library.cpp src/mip_chain.cpp src/undergrowth_cards.cpp)
add_library(sylva::texture ALIAS sylva_texture)
target_include_directories(sylva_texture PUBLIC include)
target_link_libraries(sylva_texture PUBLIC glm::glm sylva::model PRIVATE PkgConfig::XXHASH)
sylva_target_defaults(sylva_texture MODEL)
