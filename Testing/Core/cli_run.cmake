# fresh_work(ARCHIVE): an empty ${WORK} with ARCHIVE (a .tar.xz) unpacked in it.
function(fresh_work archive)
  file(REMOVE_RECURSE ${WORK})
  file(MAKE_DIRECTORY ${WORK})
  execute_process(COMMAND tar -xJf ${archive} -C ${WORK} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "cannot unpack ${archive}")
  endif()
endfunction()

# run(COMMAND...): runs it, prints its output, fails the test on a non-zero
# exit; its standard output is left in last_output.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(rc)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

# refused(PATTERN COMMAND...): runs it; it must exit non-zero with PATTERN in
# its error and leave no file where its -o names one. Its error is left in
# last_error.
function(refused pattern)
  list(FIND ARGN -o at)
  set(output "")
  if(at GREATER -1)
    math(EXPR at "${at} + 1")
    list(GET ARGN ${at} output)
    file(REMOVE ${output})
  endif()
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "not refused with '${pattern}' (exit ${rc}): ${ARGN}")
  endif()
  if(output AND EXISTS ${output})
    message(FATAL_ERROR "a refused command left ${output}")
  endif()
  set(last_error "${err}" PARENT_SCOPE)
endfunction()
