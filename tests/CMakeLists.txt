include(Catch)
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

function(frictionless_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(${name} PRIVATE frictionless_common Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

# Tests that take tens of seconds in Release: labelled "slow"; test.sh runs them in the Release
# pass and leaves them out of the (5x slower) sanitizer pass.
function(frictionless_slow_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(${name} PRIVATE frictionless_common Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS slow)
endfunction()

frictionless_test(test_common test_integrators.cpp test_events.cpp test_run_loop.cpp test_statistics.cpp test_io.cpp)

frictionless_test(test_slider test_slider.cpp)
target_link_libraries(test_slider PRIVATE slider_model)

# Command-line contract of `slider`: one clear error line and a non-zero exit on bad input.
function(slider_cli_fails name regex)
  add_test(NAME "slider cli: ${name}" COMMAND slider ${ARGN})
  set_tests_properties("slider cli: ${name}" PROPERTIES WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
slider_cli_fails("negative H is an error" "error: --H must be a positive number" --profile sine --H -1)
slider_cli_fails("unknown profile is an error" "unknown profile 'zigzag'" --profile zigzag)
slider_cli_fails("missing table file is an error" "cannot read table" --profile table --table /nonexistent.csv)
slider_cli_fails("runaway force is an error" "runs away" --drive force --F 50 --damping 0.01)
add_test(NAME "slider cli: --json prints one JSON object with the contract keys"
         COMMAND ${CMAKE_COMMAND} -DSLIDER=$<TARGET_FILE:slider> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_slider_json.cmake)

frictionless_test(test_granular test_granular.cpp)
target_link_libraries(test_granular PRIVATE granular_engine)

frictionless_slow_test(test_shear test_shear.cpp)
target_link_libraries(test_shear PRIVATE granular_engine)

frictionless_slow_test(test_static test_static.cpp)
target_link_libraries(test_static PRIVATE granular_engine)

function(granular_cli_fails name regex)
  add_test(NAME "granular cli: ${name}" COMMAND granular ${ARGN})
  set_tests_properties("granular cli: ${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
granular_cli_fails("N < 2 is an error" "system.N" prepare --N 1)
granular_cli_fails("negative kappa is an error" "material.kappa" prepare --kappa -5)
granular_cli_fails("a missing file is an error" "cannot read" analyze /nonexistent.cfg)
granular_cli_fails("collide reports a sticking pair" "sticks" collide --zeta 0.98 --damping-convention tangent)
granular_cli_fails("shear needs --from or --resume" "exactly one of --from or --resume" shear --I 0.1)
granular_cli_fails("static rejects a fractional budget" "--budget must be a whole number" static --from ${CMAKE_CURRENT_SOURCE_DIR}/data/none.cfg --budget 2.5)
granular_cli_fails("static rejects a negative tau step" "--tau-step must be > 0" static --from ${CMAKE_CURRENT_SOURCE_DIR}/data/none.cfg --tau-step -1)
add_test(NAME "granular cli: prepare, shear, sweep and static print the contract JSON keys"
         COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_granular_sweep.cmake)

add_executable(bench_integrators bench_integrators.cpp)
target_link_libraries(bench_integrators PRIVATE frictionless_common)
target_include_directories(bench_integrators PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(slider_bench bench_slider.cpp)
target_link_libraries(slider_bench PRIVATE slider_model)
