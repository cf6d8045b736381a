# require_json_keys(<json text> <label> <key>...): FATAL_ERROR naming the first key missing from the
# JSON object (used by the command-line contract checks, run with cmake -P).
function(require_json_keys json label)
  foreach(key ${ARGN})
    string(JSON v ERROR_VARIABLE err GET "${json}" ${key})
    if(err)
      message(FATAL_ERROR "${label}: key '${key}' missing (${err})")
    endif()
  endforeach()
endfunction()
