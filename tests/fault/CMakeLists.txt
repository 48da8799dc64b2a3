# HIL with UART corruption (host build only: the host and the flight side both run here).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME fault.hil_uart_corruption
           COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run_hil_uart_fault.sh"
                   $<TARGET_FILE:kestrel_hil_host> $<TARGET_FILE:kestrel_flight>
                   "${PROJECT_SOURCE_DIR}/docs/scenarios/faults/uart-corruption.json")
  set_tests_properties(fault.hil_uart_corruption PROPERTIES LABELS fault TIMEOUT 300
                       ENVIRONMENT "HIL_DURATION=6")
endif()
