add_subdirectory(meshmark)
