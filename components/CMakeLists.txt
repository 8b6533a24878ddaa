add_subdirectory(dds)
add_subdirectory(slam)
add_subdirectory(simulator)
add_subdirectory(victim_detection)
