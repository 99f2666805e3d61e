# sylva_gltf: the forest as glTF 2.0 binary — tree meshes skinned from the elements, the
# shared ones and the leaf clouds placed with EXT_mesh_gpu_instancing, bark and leaf
# textures, the terrain, the camera, the sun, the wind as skins and animation channels.
# The container is TinyGLTF's (Debian's libtinygltf-dev); textures are PNG through stb.
find_package(TinyGLTF REQUIRED)
find_path(STB_IMAGE_WRITE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY NAMES stb REQUIRED)
add_library(sylva_gltf STATIC src/forest_export.cpp)
add_library(sylva::gltf ALIAS sylva_gltf)
target_include_directories(sylva_gltf PUBLIC include PRIVATE ${STB_IMAGE_WRITE_DIR})
target_link_libraries(sylva_gltf PUBLIC sylva::model sylva::scene sylva::texture glm::glm nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF ${STB_LIBRARY})
target_compile_definitions(sylva_gltf PRIVATE SYLVA_VERSION="${PROJECT_VERSION}")
sylva_target_defaults(sylva_gltf)
