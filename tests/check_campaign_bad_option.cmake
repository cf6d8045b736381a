# granular campaign --dry-run: a run whose plan options its subcommand does not take
# (tests/data/campaign_bad_option.toml: --cel-mass), or takes but the run would not use
# (tests/data/campaign_unused_option.toml: --relax-time under the inertial cell law;
# tests/data/campaign_material_option.toml: --zeta on the campaign's own pack), fails the whole
# campaign before anything runs, naming the run and the option.
foreach(case "campaign_bad_option;D_N1372_k8400_s1_I0.001_typo;--cel-mass"
             "campaign_unused_option;D_N1372_k8400_s1_I0.001_unused;--relax-time applies only to --cell-law first-order"
             "campaign_material_option;D_N1372_k8400_s1_I0.001_material;--zeta apply to LAMMPS data files only")
  list(GET case 0 plan)
  list(GET case 1 run)
  list(GET case 2 option)
  execute_process(COMMAND ${GRANULAR} campaign ${SRC}/tests/data/${plan}.toml --dry-run
                  WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${plan}: --dry-run accepted the plan:\n${out}${err}")
  endif()
  if(NOT err MATCHES "${run}" OR NOT err MATCHES "${option}")
    message(FATAL_ERROR "${plan}: the error does not name the run ${run} and '${option}':\n${err}")
  endif()
  if(out MATCHES "est\\.")
    message(FATAL_ERROR "${plan}: tasks were listed before the error:\n${out}")
  endif()
endforeach()
