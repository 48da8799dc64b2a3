# Linux platform: file access, the tools and the benchmark driver. May use exceptions and the
# standard library freely; none of it flies inside core/.
# mbedTLS for SHA-256 (MAVLink 2 signing); Debian ships no CMake config for 2.28.
find_path(MBEDTLS_INCLUDE_DIR mbedtls/sha256.h REQUIRED)
find_library(MBEDCRYPTO_LIBRARY mbedcrypto REQUIRED)

file(GLOB platform_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/link/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/hil/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/log/*.cpp")
add_library(kestrel_platform STATIC ${platform_sources})
target_include_directories(kestrel_platform PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_include_directories(kestrel_platform PRIVATE "${MBEDTLS_INCLUDE_DIR}")
target_link_libraries(kestrel_platform PUBLIC kestrel_core kestrel_hal nlohmann_json::nlohmann_json
                      "${MBEDCRYPTO_LIBRARY}")
target_compile_definitions(kestrel_platform PUBLIC
  KESTREL_BOARD_PARAMS="${KESTREL_BOARD_DIR}/defaults.params")
target_compile_options(kestrel_platform PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

# Target cameras on Linux: V4L2 capture and AprilTag 3 (Debian libapriltag-dev; its CMake config
# hard-codes the host's library path, so it is found by hand). Threads run outside the core loop.
find_path(APRILTAG_INCLUDE_DIR apriltag/apriltag.h REQUIRED)
find_library(APRILTAG_LIBRARY NAMES apriltag libapriltag.so.3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB camera_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/camera/*.cpp")
add_library(kestrel_camera STATIC ${camera_sources})
target_include_directories(kestrel_camera PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_include_directories(kestrel_camera SYSTEM PUBLIC "${APRILTAG_INCLUDE_DIR}")
target_link_libraries(kestrel_camera PUBLIC kestrel_core kestrel_hal "${APRILTAG_LIBRARY}"
                      Threads::Threads m PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(kestrel_camera PRIVATE
  KESTREL_BOARD_SENSORS="${KESTREL_BOARD_DIR}/sensors.json")
target_compile_options(kestrel_camera PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

add_executable(kestrel_info tools/kestrel_info.cpp)
target_link_libraries(kestrel_info PRIVATE kestrel_platform)

# The main job: one simulated mission and its report.
add_executable(kestrel_sim tools/kestrel_sim.cpp)
target_link_libraries(kestrel_sim PRIVATE kestrel_platform)

# The flight executable, and the host side of hardware-in-the-loop (docs/hil.md).
add_executable(kestrel_flight tools/kestrel_flight.cpp)
target_link_libraries(kestrel_flight PRIVATE kestrel_platform kestrel_camera)
add_executable(kestrel_hil_host tools/kestrel_hil_host.cpp)
target_link_libraries(kestrel_hil_host PRIVATE kestrel_platform)
# Re-runs the tracker on a flight log's inputs (docs/flight_log.md).
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/tools/kestrel_replay.cpp")
  add_executable(kestrel_replay tools/kestrel_replay.cpp)
  target_link_libraries(kestrel_replay PRIVATE kestrel_platform)
endif()

# The Table II tracking campaign (kestrel_bench track), also exercised by the sim tests; it
# needs no benchmark library, so it is built in every configuration.
add_library(kestrel_track_suite STATIC bench/suite_track.cpp bench/bench_stats.cpp)
target_link_libraries(kestrel_track_suite PUBLIC kestrel_platform)
target_compile_options(kestrel_track_suite PRIVATE -Wall -Wextra -Werror)

if(KESTREL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
  list(REMOVE_ITEM bench_sources "${CMAKE_CURRENT_SOURCE_DIR}/bench/suite_track.cpp"
       "${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_stats.cpp")
  add_executable(kestrel_bench ${bench_sources})
  target_link_libraries(kestrel_bench PRIVATE kestrel_platform kestrel_track_suite benchmark::benchmark
                        nlohmann_json::nlohmann_json)
  target_compile_options(kestrel_bench PRIVATE -Wall -Wextra -Werror)
endif()
