# sylva_vk: the only module that calls the Vulkan API. The headless context (device
# selection, submission, fault injection, debug names), and one file per object kind:
# resources (buffers, images, views, shader modules), render passes and framebuffers
# (derived from attachment descriptions, cached), graphics pipelines and the persisted
# pipeline cache, descriptors, samplers (cached), query pools, uploads, and CommandList,
# through which every command is recorded.
find_package(Vulkan REQUIRED)
add_library(sylva_vk STATIC src/context.cpp src/resources.cpp src/commands.cpp src/render_pass.cpp src/pipeline.cpp
  src/descriptors.cpp src/sampler.cpp src/query_pool.cpp src/upload.cpp)
add_library(sylva::vk ALIAS sylva_vk)
target_include_directories(sylva_vk PUBLIC include)
target_link_libraries(sylva_vk PUBLIC Vulkan::Vulkan)
sylva_target_defaults(sylva_vk VULKAN)
