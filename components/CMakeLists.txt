add_subdirectory(dds)
add_subdirectory(tools)
add_subdirectory(slam)
