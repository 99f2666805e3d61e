# sylva_model: elements, rule sets, growth, forest planting. No Vulkan here.
add_library(sylva_model STATIC
  src/prng.cpp
  src/geometry.cpp
  src/element_set.cpp
  src/element_validation.cpp
  src/rule_set.cpp
  src/growth.cpp
  src/forest.cpp
  src/tree_mesh.cpp
  src/json_reader.cpp
  src/json_text.cpp
  src/frame_instances.cpp
  src/animation.cpp
  src/tessellation.cpp
  src/leaf_cloud.cpp
  src/tree_measure.cpp
  src/far_trees.cpp
  src/terrain.cpp
  src/undergrowth.cpp
)
add_library(sylva::model ALIAS sylva_model)
target_include_directories(sylva_model PUBLIC include PRIVATE src)
target_link_libraries(sylva_model
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp PkgConfig::XXHASH meshoptimizer::meshoptimizer OpenMP::OpenMP_CXX)
target_compile_definitions(sylva_model PUBLIC GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)
sylva_target_defaults(sylva_model MODEL)
