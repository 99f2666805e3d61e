add_subdirectory(unit)
add_subdirectory(render)
add_subdirectory(server)
add_subdirectory(deploy)
