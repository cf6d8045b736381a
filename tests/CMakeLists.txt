include(Catch)
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

function(frictionless_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(${name} PRIVATE frictionless_common Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

frictionless_test(test_common test_integrators.cpp test_events.cpp test_run_loop.cpp test_statistics.cpp test_io.cpp)

add_executable(bench_integrators bench_integrators.cpp)
target_link_libraries(bench_integrators PRIVATE frictionless_common)
target_include_directories(bench_integrators PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
