# jemalloc with transparent huge pages for the executables (not the
# libraries: the ParaView plugin keeps ParaView's allocator). Off under the
# sanitizers, which bring their own allocator.
option(MESHMARK_WITH_JEMALLOC "Link the executables with jemalloc and huge pages (libjemalloc-dev)" ON)
add_library(meshmark_allocator INTERFACE)
if(MESHMARK_WITH_JEMALLOC AND NOT MESHMARK_SANITIZE)
  find_library(MESHMARK_JEMALLOC_LIBRARY NAMES jemalloc)
  if(MESHMARK_JEMALLOC_LIBRARY)
    add_library(meshmark_jemalloc_options OBJECT jemalloc_options.c)
    target_sources(meshmark_allocator INTERFACE $<TARGET_OBJECTS:meshmark_jemalloc_options>)
    target_link_libraries(meshmark_allocator INTERFACE ${MESHMARK_JEMALLOC_LIBRARY})
    message(STATUS "jemalloc: ${MESHMARK_JEMALLOC_LIBRARY}")
  else()
    message(STATUS "jemalloc not found: the system allocator (large meshes are slower)")
  endif()
endif()
