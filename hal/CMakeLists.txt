# Interfaces only; platforms implement them.
add_library(kestrel_hal INTERFACE)
target_include_directories(kestrel_hal INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(kestrel_hal INTERFACE kestrel_core)
