# Fuzzing (docs/fuzzing.md). The targets are plain functions in targets/; the corpus replay test
# (kestrel_test_fuzz, every build and board) feeds them every committed corpus input, and with
# KESTREL_FUZZ (preset "fuzz", clang only) each also becomes a libFuzzer executable.
set(KESTREL_FUZZ_TARGETS mavlink_parser scenario_parser params_parser predictor_stream)
set(fuzz_target_sources "${CMAKE_CURRENT_SOURCE_DIR}/targets/fuzz_support.cpp")
foreach(name ${KESTREL_FUZZ_TARGETS})
  list(APPEND fuzz_target_sources "${CMAKE_CURRENT_SOURCE_DIR}/targets/${name}.cpp")
endforeach()

# The simulator sources the targets reach (the scenario parser and builder), compiled in directly
# rather than through kestrel_simulation: the cross builds have no simulator library, and the
# clang + sanitizer build of all of it would count in CI's time.
set(platform_dir "${PROJECT_SOURCE_DIR}/platform_linux")
set(fuzz_platform_sources "${platform_dir}/sim/scenario_parse.cpp"
  "${platform_dir}/sim/scenario_build.cpp" "${platform_dir}/sim/fault_parse.cpp"
  "${platform_dir}/sim/waypoint_target.cpp"
  "${platform_dir}/sim/target_motion.cpp" "${platform_dir}/sim/target_path.cpp")

if(TARGET kestrel_test_fuzz)
  target_sources(kestrel_test_fuzz PRIVATE ${fuzz_target_sources})
  if(NOT KESTREL_BUILD_SIM)
    target_sources(kestrel_test_fuzz PRIVATE ${fuzz_platform_sources})
  endif()
  target_include_directories(kestrel_test_fuzz PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/targets")
  target_compile_definitions(kestrel_test_fuzz PRIVATE
    KESTREL_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
endif()

if(KESTREL_FUZZ)
  # The targets are compiled once and linked into every executable.
  add_library(kestrel_fuzz_targets OBJECT ${fuzz_target_sources})
  target_include_directories(kestrel_fuzz_targets PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/targets")
  target_compile_options(kestrel_fuzz_targets PRIVATE -Wall -Wextra -Werror)
  target_sources(kestrel_fuzz_targets PRIVATE "${platform_dir}/link/sha256_mbedtls.cpp"
                 ${fuzz_platform_sources})
  target_include_directories(kestrel_fuzz_targets PUBLIC "${PROJECT_SOURCE_DIR}")
  target_include_directories(kestrel_fuzz_targets PRIVATE "${MBEDTLS_INCLUDE_DIR}")
  target_compile_definitions(kestrel_fuzz_targets PUBLIC
    KESTREL_BOARD_PARAMS="${KESTREL_BOARD_DIR}/defaults.params")
  target_link_libraries(kestrel_fuzz_targets PUBLIC kestrel_core kestrel_hal kestrel_sim_world
                        nlohmann_json::nlohmann_json "${MBEDCRYPTO_LIBRARY}")
  foreach(name ${KESTREL_FUZZ_TARGETS})
    set(exe kestrel_fuzz_${name})
    add_executable(${exe} libfuzzer/fuzz_entry.cpp $<TARGET_OBJECTS:kestrel_fuzz_targets>)
    target_compile_definitions(${exe} PRIVATE KESTREL_FUZZ_TARGET=fuzz_${name})
    target_link_libraries(${exe} PRIVATE kestrel_fuzz_targets)
    # libFuzzer's main and its coverage hooks; everything else was compiled with
    # -fsanitize=fuzzer-no-link by the top-level KESTREL_FUZZ block.
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
