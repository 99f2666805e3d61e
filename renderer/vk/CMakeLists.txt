# sylva_vk: headless Vulkan context and small RAII resource types. The only module that
# talks to the Vulkan API directly.
find_package(Vulkan REQUIRED)
add_library(sylva_vk STATIC src/context.cpp src/resources.cpp)
add_library(sylva::vk ALIAS sylva_vk)
target_include_directories(sylva_vk PUBLIC include)
target_link_libraries(sylva_vk PUBLIC Vulkan::Vulkan)
sylva_target_defaults(sylva_vk VULKAN)
