# Shared by the CLI test scripts (include()d): runs a command and fails unless it exits with
# `code`; leaves its output in last_out / last_err.
function(expect_exit code)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL ${code})
    message(FATAL_ERROR "expected exit ${code}, got ${rc}: ${ARGN}\nstdout: ${out}\nstderr: ${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

# Fails unless every string after `text` occurs in it; `what` names the text in the message.
function(expect_contains what text)
  foreach(needle ${ARGN})
    string(FIND "${text}" "${needle}" pos)
    if(pos EQUAL -1)
      message(FATAL_ERROR "${what} lacks '${needle}':\n${text}")
    endif()
  endforeach()
endfunction()

# Fails unless the JSON document has every key after `json` (at the path given by JSON_PATH, a
# list of keys/indices, if set).
function(expect_json_keys what json)
  foreach(key ${ARGN})
    string(JSON value ERROR_VARIABLE jerr GET "${json}" ${JSON_PATH} ${key})
    if(jerr)
      message(FATAL_ERROR "${what} lacks '${key}'")
    endif()
  endforeach()
endfunction()

# For the scripts that run a python3 program of the repo: fails unless every variable after
# `usage` is defined (the message shows `usage`), recreates WORK and sets PYTHON3.
macro(python_test_setup usage)
  foreach(var ${ARGN})
    if(NOT DEFINED ${var})
      message(FATAL_ERROR "usage: ${usage} (${var} missing)")
    endif()
  endforeach()
  file(REMOVE_RECURSE ${WORK})
  file(MAKE_DIRECTORY ${WORK})
  find_program(PYTHON3 NAMES python3)
  if(NOT PYTHON3)
    message(FATAL_ERROR "python3 not found on PATH")
  endif()
endmacro()
