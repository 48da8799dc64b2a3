# Worst-case fixtures (shared by the gtest checks in kestrel_test_wcet and the callgrind runner)
# and the runner kestrel_wcet, which scripts/wcet.sh runs under valgrind --tool=callgrind.
file(GLOB wcet_fixture_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fixtures/*.cpp")
add_library(kestrel_wcet_fixtures STATIC ${wcet_fixture_sources})
target_link_libraries(kestrel_wcet_fixtures PUBLIC kestrel_core kestrel_hal kestrel_platform)
target_include_directories(kestrel_wcet_fixtures PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
target_compile_options(kestrel_wcet_fixtures PRIVATE -Wall -Wextra -Werror
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

target_link_libraries(kestrel_test_wcet PRIVATE kestrel_wcet_fixtures)

add_executable(kestrel_wcet runner/main.cpp)
target_link_libraries(kestrel_wcet PRIVATE kestrel_wcet_fixtures)
target_compile_options(kestrel_wcet PRIVATE -Wall -Wextra -Werror)
# valgrind/callgrind.h (the valgrind package): client requests that bracket the measured stage.
find_path(KESTREL_CALLGRIND_INCLUDE valgrind/callgrind.h)
if(KESTREL_CALLGRIND_INCLUDE)
  target_include_directories(kestrel_wcet SYSTEM PRIVATE "${KESTREL_CALLGRIND_INCLUDE}")
  target_compile_definitions(kestrel_wcet PRIVATE KESTREL_HAVE_CALLGRIND=1)
endif()
