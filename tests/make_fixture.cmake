# One procedure-O fixture pack for the granular tests: GRANULAR prepare --N N --seed SEED into OUT.
get_filename_component(dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
execute_process(COMMAND ${GRANULAR} prepare --N ${N} --seed ${SEED} --out ${OUT} RESULT_VARIABLE r OUTPUT_QUIET ERROR_QUIET)
if(NOT r EQUAL 0)
  message(FATAL_ERROR "granular prepare --N ${N} --seed ${SEED} failed (exit ${r})")
endif()
