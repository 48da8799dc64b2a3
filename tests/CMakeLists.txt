# One test executable per area (compile time is what dominates CI), every test registered with
# ctest under a label naming its area. Tests whose name contains "Slow" also get the label
# `slow`; the qemu test presets skip them by name (label filters do not see the labels of tests
# discovered at test time, DISCOVERY_MODE PRE_TEST).
find_package(GTest REQUIRED)

add_library(kestrel_alloc_guard OBJECT support/alloc_guard.cpp)
target_link_libraries(kestrel_alloc_guard PUBLIC GTest::gtest)
target_include_directories(kestrel_alloc_guard PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")

include(GoogleTest)

function(kestrel_test_area area)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp")
  if(NOT sources)
    return()
  endif()
  # Without the simulator (cross presets) an area keeps only the files that do not need it.
  if(NOT KESTREL_BUILD_SIM)
    list(REMOVE_ITEM sources ${KESTREL_DESK_TEST_SOURCES})
  endif()
  set(target kestrel_test_${area})
  add_executable(${target} ${sources} $<TARGET_OBJECTS:kestrel_alloc_guard>)
  target_link_libraries(${target} PRIVATE kestrel_core kestrel_hal kestrel_platform kestrel_sim_world
                        kestrel_alloc_guard GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_definitions(${target} PRIVATE
    KESTREL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    KESTREL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # GCC flags uninitialised reads inside Eigen expression templates on 32-bit Arm; false positives.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  # Discovery at test time keeps cross builds from running target binaries while building.
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
    TEST_FILTER "-*Slow*" PROPERTIES LABELS "${area}")
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
    TEST_FILTER "*Slow*" PROPERTIES LABELS "${area};slow")
endfunction()

# Areas testing what flies build everywhere; the simulator's areas only with KESTREL_BUILD_SIM.
set(KESTREL_DESK_TEST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/hil/mavlink_vehicle_test.cpp")
set(flight_areas base math qp predict map search corridor traj backend sched tracker link hil wcet
                 fuzz)
set(desk_areas)
set(sim_library)
if(KESTREL_BUILD_SIM)
  set(desk_areas sim fault replay)
  set(sim_library kestrel_simulation)
endif()
foreach(area ${flight_areas} ${desk_areas})
  kestrel_test_area(${area} ${sim_library})
endforeach()
kestrel_test_area(camera kestrel_camera)
if(KESTREL_BUILD_SIM)
  target_link_libraries(kestrel_test_sim PRIVATE kestrel_track_suite)
endif()

# Areas with build pieces of their own (fixture runners, fuzz targets) keep them in a
# CMakeLists.txt inside their folder.
foreach(area wcet ${desk_areas} fuzz)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()

# A short lockstep HIL mission: kestrel_hil_host (always the host build) against kestrel_flight
# over a pseudo-terminal and a Unix socket; in cross builds the flight side runs under qemu.
if(NOT CMAKE_CROSSCOMPILING AND KESTREL_BUILD_SIM)
  add_test(NAME hil.mission COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/hil/run_hil_mission.sh"
           $<TARGET_FILE:kestrel_hil_host> $<TARGET_FILE:kestrel_flight>)
elseif(CMAKE_CROSSCOMPILING)
  set(KESTREL_HIL_HOST "${PROJECT_SOURCE_DIR}/build/host/bin/kestrel_hil_host" CACHE FILEPATH
      "the host build's kestrel_hil_host, for the cross HIL test")
  add_test(NAME hil.mission COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/hil/run_hil_mission.sh"
           "${KESTREL_HIL_HOST}" $<TARGET_FILE:kestrel_flight> ${CMAKE_CROSSCOMPILING_EMULATOR})
endif()
if(TEST hil.mission)
  set_tests_properties(hil.mission PROPERTIES LABELS hil TIMEOUT 300
                       ENVIRONMENT "HIL_DURATION=4;HIL_MIN_TRACKING=0.6")
endif()
# On the host the flight side's log must also replay identically (docs/flight_log.md).
if(TEST hil.mission AND NOT CMAKE_CROSSCOMPILING)
  set_property(TEST hil.mission APPEND PROPERTY ENVIRONMENT "HIL_REPLAY=$<TARGET_FILE:kestrel_replay>")
endif()

# kestrel_flight refuses to start when a camera of its sensor rig is missing (exit 2, naming it).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME camera.flight_refuses_missing_camera
           COMMAND bash -c [=[out=$("$0" --sensors "$1" --uart /dev/null 2>&1); rc=$?; echo "$out"
                              [[ $rc == 2 && $out == *"camera 0: /dev/kestrel-no-such-camera"* ]]]=]
                   $<TARGET_FILE:kestrel_flight> "${CMAKE_CURRENT_SOURCE_DIR}/data/sensors_missing_camera.json")
  set_tests_properties(camera.flight_refuses_missing_camera PROPERTIES LABELS camera)
endif()

# MAVLink interoperability against node-mavlink (an independent implementation, pinned in
# tests/interop/package-lock.json and installed by scripts/setup.sh). Host only: node runs here.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND NOT CMAKE_CROSSCOMPILING)
  add_executable(mavlink_interop_tool interop/mavlink_interop_tool.cpp)
  target_link_libraries(mavlink_interop_tool PRIVATE kestrel_platform nlohmann_json::nlohmann_json)
  add_test(NAME interop.kestrel_to_node
           COMMAND "${NODE_EXECUTABLE}" check_kestrel_frames.js $<TARGET_FILE:mavlink_interop_tool>
                   "${CMAKE_CURRENT_BINARY_DIR}/interop_k2n"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/interop")
  add_test(NAME interop.node_to_kestrel
           COMMAND "${NODE_EXECUTABLE}" check_node_frames.js $<TARGET_FILE:mavlink_interop_tool>
                   "${CMAKE_CURRENT_BINARY_DIR}/interop_n2k"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/interop")
  set_tests_properties(interop.kestrel_to_node interop.node_to_kestrel PROPERTIES LABELS interop)
endif()

# Policy checks on the sources themselves (host only: they read files, they run no target code).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME base.core_header_policy
           COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/check_core_headers.sh" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(base.core_header_policy PROPERTIES LABELS base)
endif()
