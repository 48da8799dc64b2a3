# Linux platform: file access, the tools and the benchmark driver. May use exceptions and the
# standard library freely; none of it flies inside core/.
# mbedTLS for SHA-256 (MAVLink 2 signing); Debian ships no CMake config for 2.28.
find_path(MBEDTLS_INCLUDE_DIR mbedtls/sha256.h REQUIRED)
find_library(MBEDCRYPTO_LIBRARY mbedcrypto REQUIRED)
# zlib for CRC-32 (the flight log and the HIL socket protocol).
find_package(ZLIB REQUIRED)

# Two libraries: kestrel_platform is what the flight computer runs (files, the UART and clock, the
# flight log, the flight side of HIL); kestrel_simulation is the desk side (the simulator, the HIL
# host, replay reports), which the cross presets do not build (KESTREL_BUILD_SIM).
file(GLOB platform_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/link/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/hil/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/log/*.cpp")
set(desk_sources "${CMAKE_CURRENT_SOURCE_DIR}/hil/hil_host.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/hil/mavlink_vehicle.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/log/sim_records.cpp")
list(REMOVE_ITEM platform_sources ${desk_sources})
add_library(kestrel_platform STATIC ${platform_sources})
target_include_directories(kestrel_platform PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_include_directories(kestrel_platform PRIVATE "${MBEDTLS_INCLUDE_DIR}")
target_link_libraries(kestrel_platform PUBLIC kestrel_core kestrel_hal nlohmann_json::nlohmann_json
                      "${MBEDCRYPTO_LIBRARY}" PRIVATE ZLIB::ZLIB)
target_compile_definitions(kestrel_platform PUBLIC
  KESTREL_BOARD_PARAMS="${KESTREL_BOARD_DIR}/defaults.params")
target_compile_options(kestrel_platform PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

# The simulator's world model (obstacles and the queries on them) is also where the tests get
# their maps from, so it is built in every configuration.
add_library(kestrel_sim_world STATIC sim/world.cpp)
target_include_directories(kestrel_sim_world PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(kestrel_sim_world PUBLIC kestrel_core)
target_compile_options(kestrel_sim_world PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

if(KESTREL_BUILD_SIM)
  file(GLOB sim_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp")
  list(REMOVE_ITEM sim_sources "${CMAKE_CURRENT_SOURCE_DIR}/sim/world.cpp")
  add_library(kestrel_simulation STATIC ${sim_sources} ${desk_sources})
  target_link_libraries(kestrel_simulation PUBLIC kestrel_platform kestrel_sim_world)
  target_compile_options(kestrel_simulation PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)
endif()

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

# The flight executable (docs/hil.md for its HIL mode).
add_executable(kestrel_flight tools/kestrel_flight.cpp)
target_link_libraries(kestrel_flight PRIVATE kestrel_platform kestrel_camera)

if(NOT KESTREL_BUILD_SIM)
  return()
endif()
# The main job: one simulated mission and its report.
add_executable(kestrel_sim tools/kestrel_sim.cpp)
target_link_libraries(kestrel_sim PRIVATE kestrel_simulation)
# The host side of hardware-in-the-loop.
add_executable(kestrel_hil_host tools/kestrel_hil_host.cpp)
target_link_libraries(kestrel_hil_host PRIVATE kestrel_simulation)
# Re-runs the tracker on a flight log's inputs (docs/flight_log.md).
add_executable(kestrel_replay tools/kestrel_replay.cpp)
target_link_libraries(kestrel_replay PRIVATE kestrel_simulation)

# The Table II tracking campaign (kestrel_bench track), also exercised by the sim tests; it
# needs no benchmark library, so it is built in every configuration.
add_library(kestrel_track_suite STATIC bench/suite_track.cpp bench/suite_track_options.cpp
            bench/bench_stats.cpp)
target_link_libraries(kestrel_track_suite PUBLIC kestrel_simulation)
target_compile_options(kestrel_track_suite PRIVATE -Wall -Wextra -Werror)

if(KESTREL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
  list(REMOVE_ITEM bench_sources "${CMAKE_CURRENT_SOURCE_DIR}/bench/suite_track.cpp"
       "${CMAKE_CURRENT_SOURCE_DIR}/bench/suite_track_options.cpp"
       "${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_stats.cpp")
  add_executable(kestrel_bench ${bench_sources})
  target_link_libraries(kestrel_bench PRIVATE kestrel_simulation kestrel_track_suite
                        benchmark::benchmark nlohmann_json::nlohmann_json)
  target_compile_options(kestrel_bench PRIVATE -Wall -Wextra -Werror)
endif()
