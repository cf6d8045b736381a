# granular campaign on a tiny plan (tests/data/campaign_tiny.toml): (1) the serial campaign finishes
# every run; (2) stopped by --stop-after (exit status 3) and started again, it ends with the same
# results as the uninterrupted one (the runs resume from their checkpoints exactly); (3) on 2 MPI
# ranks (when mpirun is there) it gives the same results too; (4) two campaigns started at once on
# the plan in one folder (two batch jobs) run every task once between them (the log locks) and give
# the same results; (5) a run on a pack whose prepare failed is never started. Results compared: summary.csv without
# its wall-time column.
set(plan ${SRC}/tests/data/campaign_tiny.toml)
function(campaign dir)  # runs in ${WORK}/${dir}; extra arguments: a launcher prefix
  file(REMOVE_RECURSE ${WORK}/${dir})
  file(MAKE_DIRECTORY ${WORK}/${dir})
  execute_process(COMMAND ${ARGN} ${GRANULAR} campaign ${plan} --cost-table ${SRC}/docs/data/cost_table.csv
                  WORKING_DIRECTORY ${WORK}/${dir} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "campaign in ${dir} failed (${rc}): ${err}")
  endif()
endfunction()
function(results dir var)  # summary.csv rows without the last column (wall_s)
  execute_process(COMMAND ${GRANULAR} campaign ${plan} --summary WORKING_DIRECTORY ${WORK}/${dir} OUTPUT_QUIET ERROR_QUIET)
  file(STRINGS ${WORK}/${dir}/campaign_tiny/summary.csv rows)
  set(out "")
  foreach(r IN LISTS rows)
    string(REGEX REPLACE ",[^,]*$" "" r "${r}")
    string(APPEND out "${r}\n")
  endforeach()
  set(${var} "${out}" PARENT_SCOPE)
endfunction()

campaign(serial)
results(serial ref)
string(REGEX MATCHALL ",done," done "${ref}")
list(LENGTH done ndone)
if(NOT ndone EQUAL 4)
  message(FATAL_ERROR "the serial campaign finished ${ndone} of 4 runs:\n${ref}")
endif()
# the tagged variant is its own run, on seed 4's pack, with its own options
file(READ ${WORK}/serial/campaign_tiny/D_N64_k8400_s4_I0.1_m0.1.json tagged)
string(JSON mass GET "${tagged}" cell_mass)
if(NOT mass EQUAL 0.1)
  message(FATAL_ERROR "the tagged variant ran with cell_mass ${mass}, not its option's 0.1")
endif()

# interrupted: the S run (~4 s) is stopped after 1 s, then the campaign is started again
file(REMOVE_RECURSE ${WORK}/stopped)
file(MAKE_DIRECTORY ${WORK}/stopped)
execute_process(COMMAND ${GRANULAR} campaign ${plan} --jobs 1 --stop-after 1 --cost-table ${SRC}/docs/data/cost_table.csv
                WORKING_DIRECTORY ${WORK}/stopped RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "--stop-after 1 should stop the campaign with exit status 3, got ${rc}: ${err}")
endif()
results(stopped partial)
if(partial STREQUAL ref)
  message(FATAL_ERROR "the stopped campaign had already finished everything: the test does not interrupt it")
endif()
execute_process(COMMAND ${GRANULAR} campaign ${plan} --cost-table ${SRC}/docs/data/cost_table.csv
                WORKING_DIRECTORY ${WORK}/stopped RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the resumed campaign failed (${rc}): ${err}")
endif()
results(stopped resumed)
if(NOT resumed STREQUAL ref)
  message(FATAL_ERROR "stopped and resumed:\n${resumed}\nuninterrupted:\n${ref}")
endif()

# two at once: execute_process runs its COMMANDs concurrently (as a pipeline; the campaign writes
# nothing to stdout but --dry-run)
file(REMOVE_RECURSE ${WORK}/twice)
file(MAKE_DIRECTORY ${WORK}/twice)
execute_process(COMMAND ${GRANULAR} campaign ${plan} --jobs 1 --cost-table ${SRC}/docs/data/cost_table.csv
                COMMAND ${GRANULAR} campaign ${plan} --jobs 1 --cost-table ${SRC}/docs/data/cost_table.csv
                WORKING_DIRECTORY ${WORK}/twice RESULTS_VARIABLE rcs ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rcs STREQUAL "0;0")
  message(FATAL_ERROR "two campaigns at once: exit statuses ${rcs}: ${err}")
endif()
string(REGEX MATCHALL "\\[campaign\\] start " starts "${err}")
list(LENGTH starts nstarts)
if(NOT nstarts EQUAL 6)  # 2 packs + 4 runs, each started once
  message(FATAL_ERROR "two campaigns at once started ${nstarts} tasks, not the plan's 6 once each:\n${err}")
endif()
results(twice both)
if(NOT both STREQUAL ref)
  message(FATAL_ERROR "two campaigns at once:\n${both}\nserial:\n${ref}")
endif()

if(MPIRUN)
  campaign(mpi ${MPIRUN} --allow-run-as-root --oversubscribe -np 2)
  results(mpi par)
  if(NOT par STREQUAL ref)
    message(FATAL_ERROR "2 MPI ranks:\n${par}\nserial:\n${ref}")
  endif()
else()
  message(STATUS "mpirun not found: the 2-rank part is skipped")
endif()

# a pack that fails (procedure O out of steps, its .cfg written anyway): the run on it is not started,
# and the campaign ends with a non-zero status naming both tasks, not an internal error
file(REMOVE_RECURSE ${WORK}/failing)
file(MAKE_DIRECTORY ${WORK}/failing)
execute_process(COMMAND ${GRANULAR} campaign ${SRC}/tests/data/campaign_failing_pack.toml --cost-table ${SRC}/docs/data/cost_table.csv
                WORKING_DIRECTORY ${WORK}/failing RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
set(fdir ${WORK}/failing/campaign_failing_pack)
if(rc EQUAL 0 OR NOT err MATCHES "2 task\\(s\\) failed: O_N64_k8400_s4 D_N64_k8400_s4_I0.1")
  message(FATAL_ERROR "a campaign whose pack failed: exit status ${rc}, expected non-zero and both tasks named failed:\n${err}")
endif()
if(NOT EXISTS ${fdir}/O_N64_k8400_s4.cfg)
  message(FATAL_ERROR "the failing prepare wrote no .cfg: the test no longer checks that a failed pack's file is not used")
endif()
if(err MATCHES "start D_N64" OR EXISTS ${fdir}/D_N64_k8400_s4_I0.1.log OR EXISTS ${fdir}/D_N64_k8400_s4_I0.1.json)
  message(FATAL_ERROR "the run on the failed pack was started:\n${err}")
endif()

# a result cut short (a full disk, a killed writer) is not a finished run: the campaign runs it again
set(cut ${WORK}/serial/campaign_tiny/D_N64_k8400_s5_I0.1.json)
file(READ ${cut} whole)
string(SUBSTRING "${whole}" 0 100 half)
file(WRITE ${cut} "${half}")
execute_process(COMMAND ${GRANULAR} campaign ${plan} --dry-run --cost-table ${SRC}/docs/data/cost_table.csv
                WORKING_DIRECTORY ${WORK}/serial RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT "${out}${err}" MATCHES "D_N64_k8400_s5_I0.1 +est")
  message(FATAL_ERROR "a result cut to 100 bytes still counts as done:\n${out}${err}")
endif()
file(WRITE ${cut} "${whole}")
