add_subdirectory(allocator)
add_subdirectory(meshmark)
