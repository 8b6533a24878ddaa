add_subdirectory(dds)
add_subdirectory(launch)
add_subdirectory(slam)
add_subdirectory(simulator)
