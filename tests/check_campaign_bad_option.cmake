# granular campaign --dry-run (tests/data/campaign_bad_option.toml): a run whose plan options its
# subcommand does not take fails the whole campaign before anything runs, naming the run and the option.
execute_process(COMMAND ${GRANULAR} campaign ${SRC}/tests/data/campaign_bad_option.toml --dry-run
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "--dry-run accepted a plan with --cel-mass:\n${out}${err}")
endif()
if(NOT err MATCHES "D_N1372_k8400_s1_I0.001_typo" OR NOT err MATCHES "--cel-mass")
  message(FATAL_ERROR "the error does not name the run and the option:\n${err}")
endif()
if(out MATCHES "est\\.")
  message(FATAL_ERROR "tasks were listed before the error:\n${out}")
endif()
