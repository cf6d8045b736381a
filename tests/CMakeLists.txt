include(Catch)
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

function(frictionless_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(${name} PRIVATE frictionless_common Catch2::Catch2)
  target_precompile_headers(${name} PRIVATE <catch2/catch.hpp>)  # parsed once per target, not per file
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}: ")
endfunction()

# The procedure-O packs of the granular tests, made once per ctest run (fixture_packs.hpp).
set(FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
foreach(pack "256;3" "128;3" "256;5" "500;5" "256;1" "256;2" "64;4")
  list(GET pack 0 n)
  list(GET pack 1 seed)
  set(t "fixture: procedure-O pack N = ${n}, seed ${seed}")
  add_test(NAME "${t}" COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DN=${n} -DSEED=${seed}
                   -DOUT=${FIXTURE_DIR}/pack_N${n}_s${seed}.cfg -P ${CMAKE_CURRENT_SOURCE_DIR}/make_fixture.cmake)
  set_tests_properties("${t}" PROPERTIES FIXTURES_SETUP granular_packs)
endforeach()
function(granular_test_properties name)
  target_compile_definitions(${name} PRIVATE FRICTIONLESS_FIXTURE_DIR="${FIXTURE_DIR}" FRICTIONLESS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

# Tests that take tens of seconds in Release: labelled "slow"; test.sh runs them in the Release
# pass and leaves them out of the (5x slower) sanitizer pass.
function(frictionless_slow_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(${name} PRIVATE frictionless_common Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS slow FIXTURES_REQUIRED granular_packs)
endfunction()

frictionless_test(test_common test_integrators.cpp test_events.cpp test_run_loop.cpp test_statistics.cpp test_io.cpp
  test_step_driver.cpp)

frictionless_test(test_slider test_slider.cpp)
target_link_libraries(test_slider PRIVATE slider_model)

# Command-line contract of `slider`: one clear error line and a non-zero exit on bad input.
# (exit status non-zero, no signal, and the message: expect_failure.cmake)
function(slider_cli_fails name regex)
  add_test(NAME "slider cli: ${name}" COMMAND ${CMAKE_COMMAND} "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake
           -- $<TARGET_FILE:slider> ${ARGN})
endfunction()
slider_cli_fails("negative H is an error" "error: --H must be a positive number" --profile sine --H -1)
slider_cli_fails("unknown profile is an error" "unknown profile 'zigzag'" --profile zigzag)
slider_cli_fails("missing table file is an error" "cannot read table" --profile table --table /nonexistent.csv)
slider_cli_fails("runaway force is an error" "runs away" --drive force --F 50 --damping 0.01)
add_test(NAME "slider cli: --json prints one JSON object with the contract keys"
         COMMAND ${CMAKE_COMMAND} -DSLIDER=$<TARGET_FILE:slider> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_slider_json.cmake)

add_executable(test_granular test_granular.cpp $<TARGET_OBJECTS:catch_main>)
target_link_libraries(test_granular PRIVATE frictionless_common Catch2::Catch2 granular_engine)
target_include_directories(test_granular PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
catch_discover_tests(test_granular TEST_PREFIX "test_granular: " PROPERTIES FIXTURES_REQUIRED granular_packs)
granular_test_properties(test_granular)

add_executable(test_pair_forces test_pair_forces.cpp $<TARGET_OBJECTS:catch_main>)
target_link_libraries(test_pair_forces PRIVATE frictionless_common Catch2::Catch2 granular_engine)
target_include_directories(test_pair_forces PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
catch_discover_tests(test_pair_forces TEST_PREFIX "test_pair_forces: " PROPERTIES FIXTURES_REQUIRED granular_packs)
granular_test_properties(test_pair_forces)

add_executable(test_grain_ids test_grain_ids.cpp $<TARGET_OBJECTS:catch_main>)
target_link_libraries(test_grain_ids PRIVATE frictionless_common Catch2::Catch2 granular_engine)
target_include_directories(test_grain_ids PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
catch_discover_tests(test_grain_ids TEST_PREFIX "test_grain_ids: " PROPERTIES FIXTURES_REQUIRED granular_packs)
granular_test_properties(test_grain_ids)

# the correctly rounded roots on the FMA ports against the hardware's (granular/simd/exact_roots.hpp)
frictionless_test(test_exact_roots test_exact_roots.cpp)

frictionless_test(test_ensemble test_ensemble.cpp)
target_link_libraries(test_ensemble PRIVATE granular_engine)

frictionless_slow_test(test_shear test_shear.cpp)
target_link_libraries(test_shear PRIVATE granular_engine)
granular_test_properties(test_shear)

frictionless_slow_test(test_static test_static.cpp)
target_link_libraries(test_static PRIVATE granular_engine)
granular_test_properties(test_static)

function(granular_cli_fails name regex)
  add_test(NAME "granular cli: ${name}" COMMAND ${CMAKE_COMMAND} "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake
           -- $<TARGET_FILE:granular> ${ARGN})
endfunction()
granular_cli_fails("N < 2 is an error" "system.N" prepare --N 1)
granular_cli_fails("negative kappa is an error" "material.kappa" prepare --kappa -5)
granular_cli_fails("a missing file is an error" "cannot read" analyze /nonexistent.cfg)
add_test(NAME "granular cli: collide reports a sticking pair" COMMAND ${CMAKE_COMMAND} -DREGEX=sticks -DEXPECT_SUCCESS=ON
         -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake -- $<TARGET_FILE:granular> collide --zeta 0.98 --damping-convention tangent)
granular_cli_fails("shear needs --from or --resume" "exactly one of --from or --resume" shear --I 0.1)
granular_cli_fails("static rejects a fractional budget" "--budget must be a whole number" static --from ${CMAKE_CURRENT_SOURCE_DIR}/data/none.cfg --budget 2.5)
granular_cli_fails("static rejects a negative tau step" "--tau-step must be > 0" static --from ${CMAKE_CURRENT_SOURCE_DIR}/data/none.cfg --tau-step -1)
granular_cli_fails("static --resume with --from is an error" "give no --from" static --resume x.cfg --from y.cfg)
# outputs are checked before any work: a path in a missing directory, or a directory, fails at once
granular_cli_fails("an output in a missing directory fails before the run" "does not exist"
                   static --from ${FIXTURE_DIR}/pack_N64_s4.cfg --table /nonexistent/dir/t.csv)
granular_cli_fails("a directory as --series fails before the run" "is a directory"
                   shear --from ${FIXTURE_DIR}/pack_N64_s4.cfg --I 0.1 --strain 1 --series ${CMAKE_CURRENT_BINARY_DIR})
granular_cli_fails("a directory as --out of prepare fails before the run" "is a directory"
                   prepare --N 64 --out ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("granular cli: an output in a missing directory fails before the run"
                     "granular cli: a directory as --series fails before the run" PROPERTIES FIXTURES_REQUIRED granular_packs)
# hostile input files (tests/data): each refused with a message naming the cause, no hang, no crash
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
granular_cli_fails("LAMMPS box with swapped bounds is refused" "yhi must exceed ylo" analyze ${D}/lammps_swapped_bounds.data)
granular_cli_fails("LAMMPS box with a huge tilt is refused at once" "is not a sheared box" analyze ${D}/lammps_huge_tilt.data)
granular_cli_fails("LAMMPS file with a duplicate atom id is refused" "appears twice" analyze ${D}/lammps_duplicate_id.data)
granular_cli_fails("a box far too large for its grains is refused" "not a pack" analyze ${D}/lammps_dilute.data)
granular_cli_fails("a squeezed cell is refused" "beyond any packing" analyze ${D}/lammps_squeezed.data)
granular_cli_fails("coincident grains are refused" "overlap by 1 a" analyze ${D}/lammps_coincident.data)
granular_cli_fails("a time step that blows up the shear is an error naming dt" "blow-up at step.*dt = 0.05 is too large"
                   shear --from ${FIXTURE_DIR}/pack_N64_s4.cfg --I 0.01 --strain 0.5 --dt 0.05)
granular_cli_fails("a shear too short for error bars is refused" "at least 20 are needed"
                   shear --from ${FIXTURE_DIR}/pack_N64_s4.cfg --I 0.01 --strain 0.001)
granular_cli_fails("an inertial number beyond 1 is refused" "--I must be in"
                   shear --from ${FIXTURE_DIR}/pack_N64_s4.cfg --I 1e6)
granular_cli_fails("a huge zeta is refused, not integrated for ever" "zeta must be in" collide --zeta 1e9)
granular_cli_fails("more threads than the machine can run are refused" "hardware threads"
                   shear --from ${FIXTURE_DIR}/pack_N64_s4.cfg --I 0.01 --threads 100000)
find_program(MPIRUN mpirun)
add_test(NAME "granular campaign: a tiny plan finishes, resumes exactly after --stop-after, and gives the same results on 2 MPI ranks and as two campaigns sharing it (each task once), and never shears a pack whose procedure O failed"
         COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DSRC=${CMAKE_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/campaign_test "-DMPIRUN=${MPIRUN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign.cmake)
add_test(NAME "granular cli: a CRLF configuration reads as the original"
         COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DIN=${FIXTURE_DIR}/pack_N64_s4.cfg
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pack_crlf.cfg -P ${CMAKE_CURRENT_SOURCE_DIR}/check_crlf.cmake)
set_tests_properties("granular cli: a time step that blows up the shear is an error naming dt"
                     "granular cli: a shear too short for error bars is refused"
                     "granular cli: an inertial number beyond 1 is refused"
                     "granular cli: more threads than the machine can run are refused"
                     "granular cli: a CRLF configuration reads as the original" PROPERTIES FIXTURES_REQUIRED granular_packs)
slider_cli_fails("a fixed step that does not resolve the motion is refused" "does not resolve the motion"
                 --profile sine --integrator rk4 --dt 1e300)
slider_cli_fails("a soft contact too stiff to integrate is refused, not run for ever" "would take"
                 --profile sine --method soft --stiffness 1e300)
add_test(NAME "granular cli: prepare, shear, sweep and static print the contract JSON keys"
         COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_granular_sweep.cmake)

add_executable(bench_integrators bench_integrators.cpp)
target_link_libraries(bench_integrators PRIVATE frictionless_common)
target_include_directories(bench_integrators PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(slider_bench bench_slider.cpp)
target_link_libraries(slider_bench PRIVATE slider_model)

# A failed sigma_22 control is never silent: exit 3 unless --allow-control-failure.
granular_cli_fails("a sigma_22 control failure is an error" "sigma_22 control failed"
                   shear --from ${FIXTURE_DIR}/pack_N64_s4.cfg --I 0.2 --strain 1 --cell-law first-order --relax-time 1000)
set_tests_properties("granular cli: a sigma_22 control failure is an error" PROPERTIES FIXTURES_REQUIRED granular_packs)

# The docs check (label docs): the generated blocks of docs/validation.md are what the committed
# data give (scripts/*.py --check; regenerate with --update).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "docs: the sigma_22-law verdicts in validation.md are up to date with docs/data/cell"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/cell_summary.py ${CMAKE_SOURCE_DIR}/docs/data/cell --granular $<TARGET_FILE:granular> --check)
add_test(NAME "docs: the control-parameter verdicts of the slow regime in validation.md are up to date with docs/data/campaign_control"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/control_summary.py --check)
add_test(NAME "docs: the procedure-S calibration in validation.md is up to date with docs/data/static_creep"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/static_calibration.py ${CMAKE_SOURCE_DIR}/docs/data/static_creep --granular $<TARGET_FILE:granular> --check)
add_test(NAME "docs: the performance numbers and verdicts in performance.md are up to date with the benchmark data"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/bench_summary.py --check)
add_test(NAME "docs: the bad-input suite's size in reliability.md is what tests/bad_inputs.txt holds"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/bad_input_summary.py --check)
add_test(NAME "docs: the N = 4000 Table III verdicts in validation.md are up to date with docs/data/campaign_table3"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/table3_summary.py --granular $<TARGET_FILE:granular> --check)
add_test(NAME "docs: the correlation strains and strain-window fluctuations in validation.md are up to date with the time series of docs/data"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/fluctuation_windows.py --check)
add_test(NAME "docs: the procedure-O verdicts in validation.md are up to date with the packs in docs/data"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/procedure_o_summary.py --check)
add_test(NAME "docs: the Eq. 6 and Eq. 11 fits and the size effect in validation.md are up to date with the campaigns' data"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/fit_summary.py --granular $<TARGET_FILE:granular> --check)
set_tests_properties("docs: the sigma_22-law verdicts in validation.md are up to date with docs/data/cell"
                     "docs: the control-parameter verdicts of the slow regime in validation.md are up to date with docs/data/campaign_control"
                     "docs: the procedure-O verdicts in validation.md are up to date with the packs in docs/data"
                     "docs: the Eq. 6 and Eq. 11 fits and the size effect in validation.md are up to date with the campaigns' data"
                     "docs: the N = 4000 Table III verdicts in validation.md are up to date with docs/data/campaign_table3"
                     "docs: the correlation strains and strain-window fluctuations in validation.md are up to date with the time series of docs/data"
                     "docs: the procedure-S calibration in validation.md is up to date with docs/data/static_creep"
                     "docs: the performance numbers and verdicts in performance.md are up to date with the benchmark data"
                     "docs: the bad-input suite's size in reliability.md is what tests/bad_inputs.txt holds"
                     PROPERTIES LABELS docs)
add_test(NAME "docs: every option of slider and of each granular subcommand is in the docs' options reference, as the program's --help describes it"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/options_reference.py
                 --granular $<TARGET_FILE:granular> --slider $<TARGET_FILE:slider> --check)
set_tests_properties("docs: every option of slider and of each granular subcommand is in the docs' options reference, as the program's --help describes it"
                     PROPERTIES LABELS docs)

# The fuzz harnesses replayed over their committed corpus (tests/fuzz; scripts/fuzz.sh fuzzes).
add_subdirectory(fuzz)

# The bad-input suite (bad_inputs.txt, docs/reliability.md): each line a hostile command of either
# program; check_bad_input.cmake asserts a clean failure that names the cause and leaves nothing.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.txt bad_lines)
set(bad_index 0)
foreach(line IN LISTS bad_lines)
  if(line MATCHES "^#" OR NOT line MATCHES " ;; ")
    continue()
  endif()
  math(EXPR bad_index "${bad_index} + 1")
  string(REPLACE " ;; " "\n" fields "${line}")
  string(REGEX MATCH "^[^\n]*" case_name "${fields}")
  string(REGEX REPLACE "^[^\n]*\n([^\n]*)\n.*$" "\\1" case_regex "${fields}")
  string(REGEX REPLACE "^[^\n]*\n[^\n]*\n" "" case_cmd "${fields}")
  set(work ${CMAKE_CURRENT_BINARY_DIR}/bad_input/${bad_index})
  string(REPLACE "@WORK@" "${work}" case_cmd "${case_cmd}")
  string(REPLACE "@WORK@" "${work}" case_regex "${case_regex}")
  string(REPLACE "@PACK@" "${FIXTURE_DIR}/pack_N64_s4.cfg" case_cmd "${case_cmd}")
  string(REPLACE "@BAD@" "${CMAKE_CURRENT_SOURCE_DIR}/data/bad" case_cmd "${case_cmd}")
  string(REPLACE "@DATA@" "${CMAKE_CURRENT_SOURCE_DIR}/data" case_cmd "${case_cmd}")
  separate_arguments(case_args UNIX_COMMAND "${case_cmd}")
  list(POP_FRONT case_args program)
  add_test(NAME "bad input: ${case_name}"
           COMMAND ${CMAKE_COMMAND} "-DREGEX=${case_regex}" -DWORK=${work} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake
                   -- $<TARGET_FILE:${program}> ${case_args})
  set_tests_properties("bad input: ${case_name}" PROPERTIES LABELS bad_input FIXTURES_REQUIRED granular_packs)
endforeach()

# The engine's environment switches (docs/granular.md): an unknown value is refused at the start,
# before any work, with the variable named (the bad-input checks, with the variable set)
foreach(var IN ITEMS FRICTIONLESS_ROOTS FRICTIONLESS_KERNEL FRICTIONLESS_SIMD FRICTIONLESS_TEAM)
  add_test(NAME "granular cli: an unknown ${var} is an error before any work"
           COMMAND ${CMAKE_COMMAND} -E env ${var}=bogus
                   ${CMAKE_COMMAND} "-DREGEX=${var}" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/env_${var}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake -- $<TARGET_FILE:granular> prepare --N 64 --out pack.cfg)
endforeach()

# Signals mid-run: SIGINT / SIGTERM to shear, static, prepare, slider and a campaign (check_signals.sh)
add_test(NAME "signals: an interrupted run exits 128 + signal, leaves no partial file, and resumes to the uninterrupted result"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_signals.sh $<TARGET_FILE:granular> $<TARGET_FILE:slider>
                 ${FIXTURE_DIR}/pack_N64_s4.cfg ${CMAKE_CURRENT_BINARY_DIR}/signals)
set_tests_properties("signals: an interrupted run exits 128 + signal, leaves no partial file, and resumes to the uninterrupted result"
                     PROPERTIES LABELS slow FIXTURES_REQUIRED granular_packs)

# The tutorials as a student runs them (tutorials/check_tutorials.py): every block of commands in a
# fresh folder, the printed numbers against tutorials/answer_key.toml, nothing written into the
# repository; and TEACHER.md's answer-key table generated from the same file.
add_test(NAME "tutorials: every block runs as written from a student's folder and its numbers match the answer key"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tutorials/check_tutorials.py)
set_tests_properties("tutorials: every block runs as written from a student's folder and its numbers match the answer key"
                     PROPERTIES LABELS "tutorials;slow" ENVIRONMENT "FL_BUILD=${CMAKE_BINARY_DIR}" TIMEOUT 1200)
add_test(NAME "docs: the answer key of TEACHER.md is generated from tutorials/answer_key.toml"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tutorials/check_tutorials.py --check)
set_tests_properties("docs: the answer key of TEACHER.md is generated from tutorials/answer_key.toml" PROPERTIES LABELS "docs;tutorials")

# Golden runs (tests/golden): one short run per procedure (O, D, S, slider) against its committed
# result, identical on the same engine (Release only: the sanitizer build's -O2 may round otherwise).
add_test(NAME "golden runs: procedures O, D, S and the slider reproduce their committed results bit for bit on the same engine"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_golden.py ${CMAKE_BINARY_DIR})
set_tests_properties("golden runs: procedures O, D, S and the slider reproduce their committed results bit for bit on the same engine"
                     PROPERTIES LABELS slow)

# Physics against the paper's numbers: Table III's N = 500 row (kappa1, I = 3.2e-2) from scratch
add_test(NAME "physics: two kappa1 packs of 500 grains follow the paper's Phi_iso(N) law and, sheared at I = 3.2e-2, give Table III's mu* and Phi, within 3 combined errors"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_table3_small.py $<TARGET_FILE:granular>
                 ${CMAKE_CURRENT_BINARY_DIR}/table3_small)
set_tests_properties("physics: two kappa1 packs of 500 grains follow the paper's Phi_iso(N) law and, sheared at I = 3.2e-2, give Table III's mu* and Phi, within 3 combined errors"
                     PROPERTIES LABELS slow)
add_test(NAME "granular campaign --dry-run: a run at half the default dt is estimated to cost twice as much, whether its option reads --dt X or --dt=X, a cost table measured on another CPU is named in a note, of several tables the one measured on this CPU prices the runs, and a named table that cannot be read is an error"
         COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign_estimate.cmake)
add_test(NAME "granular campaign: a plan option its run's subcommand does not take, or takes but the run would not use, is an error naming the run, before anything runs"
         COMMAND ${CMAKE_COMMAND} -DGRANULAR=$<TARGET_FILE:granular> -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign_bad_option.cmake)
# granular fit: the merge of runs into points (pack means, errors) and Eq. 14, recomputed independently
add_test(NAME "granular fit: points are pack means with the larger of scatter-scaled blocking and between-pack errors, never pooling protocols; Eq. 14 is the weighted line in N^-1/2"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_fit.py $<TARGET_FILE:granular>)
# the error rule of a multi-pack point in the generated blocks (fluctuations, top percentiles)
add_test(NAME "a point of packs carries the larger of its runs' own errors, combined as a mean's, and the between-pack error, a run without its own taking its siblings'"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_pack_point.py)
add_test(NAME "docs: the figures of docs/figures were drawn from the committed data (digests of their inputs)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/figure_inputs.py --check)
set_tests_properties("docs: the figures of docs/figures were drawn from the committed data (digests of their inputs)" PROPERTIES LABELS docs)
add_test(NAME "docs: every z-score README quotes is a verdict computed in a generated block of docs/"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/readme_claims.py)
set_tests_properties("docs: every z-score README quotes is a verdict computed in a generated block of docs/" PROPERTIES LABELS docs)
add_test(NAME "a z-score README quotes counts only where a block computes it for the quantity, size and fail strain README names and a value with its error or a distance in errors or a relative difference only where a block holds it (20 cases)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_claims.py)

# Side by side with LAMMPS (skipped without the Debian package lammps): the exported deck's virial
# pressure equals our contact stress, for the Hertz law and for the damping mapped to tsuji
add_test(NAME "lammps: the exported deck gives LAMMPS the same stress as ours to 1e-9 (Hertz at rest, with tsuji damping, and the pack tiled 2 x 2 x 2, which keeps its stress), and sheared the same mu* and Phi within 3 errors"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_lammps.py $<TARGET_FILE:granular>
                 ${FIXTURE_DIR}/pack_N64_s4.cfg ${FIXTURE_DIR}/pack_N500_s5.cfg ${CMAKE_CURRENT_BINARY_DIR}/lammps_check)
set_tests_properties("lammps: the exported deck gives LAMMPS the same stress as ours to 1e-9 (Hertz at rest, with tsuji damping, and the pack tiled 2 x 2 x 2, which keeps its stress), and sheared the same mu* and Phi within 3 errors"
                     PROPERTIES SKIP_RETURN_CODE 77 FIXTURES_REQUIRED granular_packs)
add_test(NAME "docs: every result in docs/data names the command that made it (provenance or its folder's PROVENANCE.md)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/data_provenance.py)
set_tests_properties("docs: every result in docs/data names the command that made it (provenance or its folder's PROVENANCE.md)" PROPERTIES LABELS docs)

# --version names the release, the commit, the build type and the instruction set (a bug report's first line)
foreach(prog slider granular)
  add_test(NAME "${prog} cli: --version names the release, commit, build type and instruction set" COMMAND $<TARGET_FILE:${prog}> --version)
  set_tests_properties("${prog} cli: --version names the release, commit, build type and instruction set" PROPERTIES
    PASS_REGULAR_EXPRESSION "^${prog} ${PROJECT_VERSION} \\(commit [^,]+, [A-Za-z]+ build, [^,]+, instruction set [a-z0-9-]+")
endforeach()

# cmake --install gives a package another project builds against (not under the sanitizers, whose
# runtime an outside project does not link)
if(NOT FRICTIONLESS_SANITIZE)
  add_test(NAME "install: find_package(Frictionless) builds and runs an outside project against the installed libraries"
           COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
  set_tests_properties("install: find_package(Frictionless) builds and runs an outside project against the installed libraries" PROPERTIES LABELS slow)
endif()

# a fresh clone runs every script it documents: nothing refers outside the repository, and the committed data stay lean
add_test(NAME "docs: no file refers outside the repository, and docs/data stays within its size budget"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/repo_checks.py)
set_tests_properties("docs: no file refers outside the repository, and docs/data stays within its size budget" PROPERTIES LABELS docs)

# a full disk (a 64 kB tmpfs) is an error naming the file for every output kind, the result still printed
add_test(NAME "a full disk is an error naming the file and the cause for every kind of output, with no partial file and the result still printed"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_full_disk.sh $<TARGET_FILE:granular> $<TARGET_FILE:slider>
                 ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
set_tests_properties("a full disk is an error naming the file and the cause for every kind of output, with no partial file and the result still printed"
                     PROPERTIES SKIP_RETURN_CODE 77 LABELS bad_input)

# the engine's layers point one way: no file of granular/<layer>/ includes a header of a layer above it
add_test(NAME "docs: the engine's layers point one way (simd < model < kernels < engine < observe < io < protocols < workflow < cli)"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/layer_check.py)
set_tests_properties("docs: the engine's layers point one way (simd < model < kernels < engine < observe < io < protocols < workflow < cli)" PROPERTIES LABELS docs)

# one numbering of the paper: every Eq./Fig./Table cited in README, docs and tutorials is the paper's (its LaTeX text)
add_test(NAME "docs: every equation, table and figure of the paper cited in README, docs and tutorials is one of the paper's, about what the text says"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/paper_refs.py --check)
set_tests_properties("docs: every equation, table and figure of the paper cited in README, docs and tutorials is one of the paper's, about what the text says" PROPERTIES LABELS docs)
add_test(NAME "docs: README's status table is the one the verdicts of docs/validation.md give"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/status_table.py --check)
set_tests_properties("docs: README's status table is the one the verdicts of docs/validation.md give" PROPERTIES LABELS docs)
add_test(NAME "tutorials: grade.py marks a right answer right and a wrong one wrong, and the prose check fails a number changed in the text"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_tutorial_key.py)
set_tests_properties("tutorials: grade.py marks a right answer right and a wrong one wrong, and the prose check fails a number changed in the text" PROPERTIES LABELS tutorials)
# an empty --out-dir (the shell's "") would put the deck into the filesystem root: refused (the
# bad-input harness cannot pass an empty argument, so bash does)
add_test(NAME "bad input: export-lammps: an empty --out-dir is refused, nothing is written into the root"
         COMMAND bash -c "rm -f /state.data.fl-test; out=$($<TARGET_FILE:granular> export-lammps --from ${FIXTURE_DIR}/pack_N64_s4.cfg --out-dir '' 2>&1); rc=$?; echo \"$out\"; [ $rc -ne 0 ] && [ $rc -lt 128 ] && echo refused-ok")
set_tests_properties("bad input: export-lammps: an empty --out-dir is refused, nothing is written into the root" PROPERTIES
  LABELS bad_input FIXTURES_REQUIRED granular_packs PASS_REGULAR_EXPRESSION "--out-dir is empty[^\n]*\nrefused-ok")
# a stray PMI_SIZE without its rank (a shell left over from an MPI job) is no MPI launch: refused,
# not a campaign that runs half its plan and exits 0
add_test(NAME "granular campaign: PMI_SIZE without PMI_RANK is refused, not taken for rank 0 of 2"
         COMMAND ${CMAKE_COMMAND} -E env PMI_SIZE=2
                 ${CMAKE_COMMAND} "-DREGEX=PMI_SIZE is set but PMI_RANK is not" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/env_pmi
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake -- $<TARGET_FILE:granular> campaign
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/campaign_tiny.toml --dry-run)
set_tests_properties("granular campaign: PMI_SIZE without PMI_RANK is refused, not taken for rank 0 of 2" PROPERTIES LABELS bad_input)
add_test(NAME "granular analyze: the forces and residual reported are the positions', not the file's stored ones"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_analyze_recomputes.py $<TARGET_FILE:granular>
                 ${FIXTURE_DIR}/pack_N64_s4.cfg ${CMAKE_CURRENT_BINARY_DIR}/analyze_recomputes)
set_tests_properties("granular analyze: the forces and residual reported are the positions', not the file's stored ones" PROPERTIES
  FIXTURES_REQUIRED granular_packs LABELS bad_input)
