# Linux platform: file access, the tools and the benchmark driver. May use exceptions and the
# standard library freely; none of it flies inside core/.
find_package(nlohmann_json 3.10 REQUIRED)

file(GLOB platform_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp")
add_library(kestrel_platform STATIC ${platform_sources})
target_include_directories(kestrel_platform PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(kestrel_platform PUBLIC kestrel_core kestrel_hal)
target_compile_definitions(kestrel_platform PUBLIC
  KESTREL_BOARD_PARAMS="${KESTREL_BOARD_DIR}/defaults.params")
target_compile_options(kestrel_platform PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

add_executable(kestrel_info tools/kestrel_info.cpp)
target_link_libraries(kestrel_info PRIVATE kestrel_platform)

if(KESTREL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
  add_executable(kestrel_bench ${bench_sources})
  target_link_libraries(kestrel_bench PRIVATE kestrel_platform benchmark::benchmark
                        nlohmann_json::nlohmann_json)
  target_compile_options(kestrel_bench PRIVATE -Wall -Wextra -Werror)
endif()
