# kestrel_sim --log and kestrel_replay end to end (exit codes, CSV, report); host builds only,
# like the HIL mission test (the script runs the binaries directly).
if(NOT CMAKE_CROSSCOMPILING AND TARGET kestrel_replay)
  add_test(NAME replay.cli COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/replay_cli.sh"
           $<TARGET_FILE:kestrel_sim> $<TARGET_FILE:kestrel_replay>
           "${PROJECT_SOURCE_DIR}/docs/scenarios/forest-simple.json")
  set_tests_properties(replay.cli PROPERTIES LABELS "replay")
endif()
