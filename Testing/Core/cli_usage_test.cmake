# The CLI's usage on CLI11: --help per command naming its options, --version,
# `dynapack help`, CLI11's errors; progress as a line per tenth of the frames
# in a log, as one bar redrawn in place on a terminal (under script(1),
# where it is installed).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)

# mentions(TEXT WHAT...): TEXT holds each WHAT.
function(mentions text)
  foreach(what ${ARGN})
    string(FIND "${text}" "${what}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "no '${what}' in:\n${text}")
    endif()
  endforeach()
endfunction()

run(${DYNAPACK} --help)
mentions("${last_output}" "Usage: dynapack" encode synth decode info compare help)
run(${DYNAPACK} help)
mentions("${last_output}" "Usage: dynapack" encode synth decode info compare)
run(${DYNAPACK} --version)
if(NOT last_output MATCHES "^dynapack [0-9]+\\.[0-9]+")
  message(FATAL_ERROR "--version says '${last_output}'")
endif()
run(${DYNAPACK} encode --help)
mentions("${last_output}" "Usage: dynapack encode [OPTIONS] INPUT..." "-o,--output OUT.dpk REQUIRED"
         --bits --max-error --lossless --array-tolerance "{space,time,elp,replica,auto,default}" "(default auto for a"
         --keyframe-interval --reference-window "--pieces P:UINT in [1 - 4096]=1" "--threads N:UINT in [0 - 1024]=0" -q,--quiet
         "step/2 of the input")
set(encode_help "${last_output}")
run(${DYNAPACK} help encode)
if(NOT last_output STREQUAL encode_help)
  message(FATAL_ERROR "'help encode' differs from 'encode --help':\n${last_output}")
endif()
run(${DYNAPACK} decode --help)
mentions("${last_output}" "Usage: dynapack decode [OPTIONS] IN.dpk" "-o,--output OUTDIR"
         "--format TEXT:{obj,vtp,null}=obj" "--threads N:UINT in [0 - 1024]=0" "--frames A:B" --salvage -q,--quiet)
run(${DYNAPACK} synth --help)
mentions("${last_output}" "Usage: dynapack synth [OPTIONS]" "--vertices N:UINT in [9 - 2147483647]=100000" "--frames F:UINT"
         --positions-only "-o,--output OUT.dpk REQUIRED" --bits --lossless --array-tolerance --pieces
         --threads "'temperature'" "'velocity'")
run(${DYNAPACK} info --help)
mentions("${last_output}" "Usage: dynapack info [OPTIONS] IN.dpk" --json --verify)
run(${DYNAPACK} compare --help)
mentions("${last_output}" "Usage: dynapack compare [OPTIONS] FILES..." "ORIGINAL... DECODED.dpk" --json "exit status 2")

# Errors in CLI11's words, and a non-zero exit.
refused("The following argument was not expected: --bogus" ${DYNAPACK} encode in -o ${WORK}/x.dpk --bogus)
refused("The following argument was not expected: frobnicate" ${DYNAPACK} frobnicate)
refused("--output is required" ${DYNAPACK} encode in)
refused("FILES: At least 2 required but received 1" ${DYNAPACK} compare in)
refused("--bits excludes --max-error" ${DYNAPACK} encode in -o ${WORK}/x.dpk --bits 8 --max-error 0.1)
refused("--max-error: must be a positive number" ${DYNAPACK} encode in -o ${WORK}/x.dpk --max-error -1)
refused("--predictor: linear not in" ${DYNAPACK} encode in -o ${WORK}/x.dpk --predictor linear)
refused("Usage: dynapack" ${DYNAPACK})

# --array-tolerance takes one value each time: the input after it stays one.
file(WRITE ${WORK}/square/0.obj "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n")
refused("names 'speed', which is no point or cell array"
        ${DYNAPACK} encode --array-tolerance speed=0.1 ${WORK}/square -o ${WORK}/x.dpk)

# In a log: a line for each tenth of the frames, per pass.
execute_process(COMMAND tar -xJf ${SAMPLE} -C ${WORK} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cannot unpack ${SAMPLE}")
endif()
set(encode ${DYNAPACK} encode ${WORK}/chicken-40 -o ${WORK}/c.dpk)
execute_process(COMMAND ${encode} RESULT_VARIABLE rc ERROR_VARIABLE log)
string(REGEX MATCHALL "encode: [0-9]+/40 frames, [0-9.]+ frames/s\n" lines "${log}")
list(LENGTH lines count)
if(rc OR NOT count EQUAL 10 OR log MATCHES "\r")
  message(FATAL_ERROR "encode's progress in a log (exit ${rc}), not 10 lines:\n${log}")
endif()
execute_process(COMMAND ${encode} -q RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT "${out}${err}" STREQUAL "")
  message(FATAL_ERROR "encode -q said: ${out}${err}")
endif()

# On a terminal: one bar, redrawn after a carriage return, with the rate,
# the time left while it runs and the time taken at the end.
find_program(SCRIPT script)
if(NOT SCRIPT)
  message(STATUS "no script(1): the progress bar on a terminal is not tested")
  return()
endif()
string(REPLACE ";" " " command "${encode}")
execute_process(COMMAND ${SCRIPT} -qec "${command}" /dev/null INPUT_FILE /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE terminal)
message("${terminal}")
if(rc OR NOT terminal MATCHES "\rencode \\[[#.]+\\]  *[0-9]+/40 +[0-9]+%  [0-9.]+ frames/s  [0-9]+:[0-9][0-9] left"
   OR NOT terminal MATCHES "\rencode \\[#+\\] 40/40 100%  [0-9.]+ frames/s  in [0-9]+:[0-9][0-9]"
   OR terminal MATCHES "encode: [0-9]+/40 frames")
  message(FATAL_ERROR "encode's progress on a terminal (exit ${rc}) is no bar redrawn in place")
endif()
execute_process(COMMAND ${SCRIPT} -qec "${command} -q" /dev/null INPUT_FILE /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE terminal)
if(rc OR NOT terminal STREQUAL "")
  message(FATAL_ERROR "encode -q on a terminal said: ${terminal}")
endif()
