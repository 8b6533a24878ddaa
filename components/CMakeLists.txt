add_subdirectory(dds)

