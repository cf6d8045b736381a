# A command-line failure test: the command must exit non-zero (not by a signal) and print a line
# matching REGEX. Usage: cmake -DREGEX=... -P expect_failure.cmake -- <command> <args...>
# With -DEXPECT_SUCCESS=ON the command must instead exit 0 and print the match.
include(${CMAKE_CURRENT_LIST_DIR}/command_after_dashes.cmake)
command_after_dashes(cmd)
execute_process(COMMAND ${cmd} RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(EXPECT_SUCCESS AND NOT r EQUAL 0)
  message(FATAL_ERROR "expected exit 0, got ${r}:\n${out}${err}")
elseif(NOT EXPECT_SUCCESS AND r EQUAL 0)
  message(FATAL_ERROR "expected a non-zero exit, got 0:\n${out}${err}")
endif()
if(NOT r MATCHES "^[0-9]+$")
  message(FATAL_ERROR "the command died (${r}) instead of failing cleanly:\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "exit ${r}, but the output does not match '${REGEX}':\n${out}${err}")
endif()
