# sylva_frame: the renderer's Vulkan-free tier. What a frame is asked (FrameParams) and
# gives (RenderedImage, FrameStats), the device's caps and policy, frame statistics, cost
# admission, scene planning, and the Renderer interface that sylva_render implements with
# Vulkan (and tests without a device). Encoders, the benchmark and the service build on
# this, not on Vulkan.
add_library(sylva_frame STATIC src/device_policy.cpp src/frame_params.cpp src/frame_statistics.cpp src/cost.cpp
  src/renderer.cpp src/scene_plan.cpp src/shadow.cpp src/ground_truth.cpp src/crown_silhouette.cpp src/cloud_order.cpp)
add_library(sylva::frame ALIAS sylva_frame)
target_include_directories(sylva_frame PUBLIC include)
target_link_libraries(sylva_frame PUBLIC sylva::model sylva::scene sylva::texture sylva::lidar sylva::gltf glm::glm PRIVATE OpenMP::OpenMP_CXX)
sylva_target_defaults(sylva_frame)
