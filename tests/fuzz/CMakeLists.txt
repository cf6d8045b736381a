# Fuzz harnesses of the readers (docs/reliability.md). Two builds of each:
# - with FRICTIONLESS_FUZZ=ON (clang): libFuzzer binaries `fuzz_<reader>`, run by scripts/fuzz.sh;
# - otherwise: `replay_<reader>`, the same harness over the committed corpus, a ctest of the
#   default suite (a reproducer added to corpus/<reader>/ stays a regression test for ever).
set(FUZZ_READERS configuration lammps scene checkpoint slider_table)
foreach(r ${FUZZ_READERS})
  if(FRICTIONLESS_FUZZ)
    add_executable(fuzz_${r} fuzz_${r}.cpp)
    target_link_options(fuzz_${r} PRIVATE -fsanitize=fuzzer)
    set(t fuzz_${r})
  else()
    add_executable(replay_${r} fuzz_${r}.cpp replay_main.cpp)
    set(t replay_${r})
    add_test(NAME "fuzz corpus: every committed ${r} input is accepted or refused, never a crash or a broken property"
             COMMAND replay_${r} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${r})
  endif()
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR})
  if(r STREQUAL "slider_table")
    target_link_libraries(${t} PRIVATE slider_model)
  else()
    target_link_libraries(${t} PRIVATE granular_engine)
  endif()
endforeach()
