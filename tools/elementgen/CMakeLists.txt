# The default element set's generator: a library (the tests build broken variants with it)
# and the `sylva-elementgen` program that writes assets/elements/.
add_library(sylva_elementgen STATIC element_builder.cpp gltf_writer.cpp)
target_include_directories(sylva_elementgen PUBLIC .)
target_link_libraries(sylva_elementgen PUBLIC sylva::model PRIVATE nlohmann_json::nlohmann_json)
sylva_target_defaults(sylva_elementgen MODEL)

add_executable(sylva-elementgen main.cpp)
target_link_libraries(sylva-elementgen PRIVATE sylva_elementgen)
sylva_target_defaults(sylva-elementgen)
