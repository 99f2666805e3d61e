# sylva_render: the Vulkan renderer behind render::Renderer (sylva_frame). Resources
# (element meshes, bark textures, foliage, per-frame buffers, render targets, layouts,
# pipelines) and passes (impostor bake, forest, tone map, readback), one file each under src/;
# ForestRenderer runs them. Shaders are compiled at build time and embedded; what they
# share with the C++ is shaders/include/shared.h.
find_package(Vulkan REQUIRED)
add_library(sylva_render STATIC src/forest_renderer.cpp src/layouts.cpp src/element_meshes.cpp src/bark_textures.cpp
  src/foliage_resources.cpp src/frame_resources.cpp src/render_targets.cpp src/pipelines.cpp src/impostor_bake_pass.cpp
  src/forest_pass.cpp src/tone_map_pass.cpp src/readback_pass.cpp)
add_library(sylva::render ALIAS sylva_render)
target_include_directories(sylva_render PUBLIC include PRIVATE src ${PROJECT_SOURCE_DIR})
target_link_libraries(sylva_render PUBLIC sylva::frame sylva::vk sylva::model sylva::scene sylva::texture)
sylva_target_defaults(sylva_render VULKAN)
sylva_add_shader(sylva_render kBranchVert branch.vert)
sylva_add_shader(sylva_render kBranchTessVert branch_tess.vert)
sylva_add_shader(sylva_render kBranchTesc branch.tesc)
sylva_add_shader(sylva_render kBranchTese branch.tese)
sylva_add_shader(sylva_render kBranchFragAux branch.frag DEFINES SYLVA_AUX)
sylva_add_shader(sylva_render kBranchFrag branch.frag)
sylva_add_shader(sylva_render kGroundVert ground.vert)
sylva_add_shader(sylva_render kGroundFragAux ground.frag DEFINES SYLVA_AUX)
sylva_add_shader(sylva_render kGroundFrag ground.frag)
sylva_add_shader(sylva_render kLeavesVert leaves.vert)
sylva_add_shader(sylva_render kLeavesFragAux leaves.frag DEFINES SYLVA_AUX)
sylva_add_shader(sylva_render kLeavesFrag leaves.frag)
sylva_add_shader(sylva_render kLeavesBakeVert leaves.vert DEFINES SYLVA_BAKE)
sylva_add_shader(sylva_render kLeavesBakeFrag leaves.frag DEFINES SYLVA_BAKE)
sylva_add_shader(sylva_render kImpostorVert impostor.vert)
sylva_add_shader(sylva_render kImpostorFragAux impostor.frag DEFINES SYLVA_AUX)
sylva_add_shader(sylva_render kImpostorFrag impostor.frag)
sylva_add_shader(sylva_render kSkyVert sky.vert)
sylva_add_shader(sylva_render kSkyFragAux sky.frag DEFINES SYLVA_AUX)
sylva_add_shader(sylva_render kSkyFrag sky.frag)
sylva_add_shader(sylva_render kToneVert tone.vert)
sylva_add_shader(sylva_render kToneFrag tone.frag)
