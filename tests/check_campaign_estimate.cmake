# granular campaign --dry-run (tests/data/campaign_dt_estimate.toml): a run's own --dt enters its
# estimate in both spellings ("--dt X", "--dt=X"): at half the default dt it costs twice the
# default run (within the 1-minute rounding of the printed estimates).
execute_process(COMMAND ${GRANULAR} campaign ${SRC}/tests/data/campaign_dt_estimate.toml --dry-run --cost-table ${SRC}/docs/data/cost_table.csv
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--dry-run failed (${rc}): ${err}")
endif()
function(minutes name var)
  if(NOT out MATCHES "${name} +est\\. ([0-9]+) min")
    message(FATAL_ERROR "no estimate in minutes for ${name} in:\n${out}")
  endif()
  set(${var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
minutes("D_N1372_k8400_s1_I0.001" base)
foreach(tag dt_split dt_joined)
  minutes("D_N1372_k8400_s1_I0.001_${tag}" m)
  math(EXPR lo "2 * ${base} - 2")
  math(EXPR hi "2 * ${base} + 2")
  if(m LESS lo OR m GREATER hi)
    message(FATAL_ERROR "${tag}: estimated ${m} min at half the dt, the default run ${base} min (expected about twice):\n${out}")
  endif()
endforeach()
