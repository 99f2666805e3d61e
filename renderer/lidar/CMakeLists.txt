# sylva_lidar: LiDAR from the posed forest on the CPU — the forest in Embree's scenes
# (skinned elements, instanced leaf clouds with their alpha test, the terrain), scanners'
# pulse patterns, beams of sub-rays merged into returns with their truth, and the files: LAS
# 1.4, PLY, and canopy rasters as float GeoTIFF (libtiff, libgeotiff).
find_package(embree 3 REQUIRED)
pkg_check_modules(LIBTIFF REQUIRED IMPORTED_TARGET libtiff-4)
find_path(GEOTIFF_INCLUDE_DIR geotiff/geotiff.h REQUIRED)
find_library(GEOTIFF_LIBRARY NAMES geotiff REQUIRED)
add_library(sylva_lidar STATIC src/scan_geometry.cpp src/scan.cpp src/point_files.cpp src/rasters.cpp)
add_library(sylva::lidar ALIAS sylva_lidar)
target_include_directories(sylva_lidar PUBLIC include PRIVATE ${GEOTIFF_INCLUDE_DIR}/geotiff)
target_link_libraries(sylva_lidar PUBLIC sylva::model sylva::scene glm::glm PRIVATE embree PkgConfig::LIBTIFF ${GEOTIFF_LIBRARY} OpenMP::OpenMP_CXX)
sylva_target_defaults(sylva_lidar)
