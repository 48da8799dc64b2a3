# Everything under core/ is platform-independent flight code: no exceptions, no RTTI, no OS headers.
file(GLOB KESTREL_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp")
add_library(kestrel_core STATIC ${KESTREL_CORE_SOURCES})
# hal/ interfaces are consumed by the core ("hal/clock.hpp"), hence the project root.
target_include_directories(kestrel_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" "${KESTREL_BOARD_DIR}"
                           "${PROJECT_SOURCE_DIR}")
target_link_libraries(kestrel_core PUBLIC Eigen3::Eigen PkgConfig::CCD)
target_compile_options(kestrel_core PRIVATE -fno-exceptions -fno-rtti)
target_compile_options(kestrel_core PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)
