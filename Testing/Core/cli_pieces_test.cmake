# The CLI for scale (issue 9): encode --pieces and --threads, decode
# --format null and --threads, info's pieces, and synth, the generated
# animation streamed into the encoder.
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)
fresh_work(${SAMPLE})

# json_number(KEY OUT): the number after "KEY": in last_output.
macro(json_number key out)
  if(NOT last_output MATCHES "\"${key}\": ([0-9.e+-]+)")
    message(FATAL_ERROR "no \"${key}\" in: ${last_output}")
  endif()
  set(${out} ${CMAKE_MATCH_1})
endmacro()

# synth: about the vertices asked for, two triangles a vertex (a closed
# grid), both arrays, the relative tolerance turned into the arrays' range
# times 1e-3; the same file twice.
foreach(copy a b)
  run(${DYNAPACK} synth --vertices 2000 --frames 12 -o ${WORK}/synth-${copy}.dpk
      --array-tolerance temperature=rel:1e-3 --array-tolerance velocity=rel:1e-3 -q)
endforeach()
file(SHA256 ${WORK}/synth-a.dpk first)
file(SHA256 ${WORK}/synth-b.dpk second)
if(NOT first STREQUAL second)
  message(FATAL_ERROR "synth gave two different files for the same arguments")
endif()
run(${DYNAPACK} info ${WORK}/synth-a.dpk --json)
json_number(vertices vertices)
json_number(triangles triangles)
json_number(frames frames)
math(EXPR twice "2 * ${vertices}")
if(vertices LESS 1900 OR vertices GREATER 2100 OR NOT triangles EQUAL twice OR NOT frames EQUAL 12)
  message(FATAL_ERROR "synth --vertices 2000 --frames 12 made ${vertices} vertices, ${triangles} triangles, ${frames} frames")
endif()
foreach(name temperature velocity)
  if(NOT last_output MATCHES "\"name\": \"${name}\", \"association\": \"point\", \"type\": \"float32\"")
    message(FATAL_ERROR "synth's file has no float32 point array '${name}'")
  endif()
endforeach()
if(NOT last_output MATCHES "\"components\": 3, \"tolerance\": \"([0-9.e+-]+)\"")
  message(FATAL_ERROR "velocity's relative tolerance did not become an absolute one")
endif()
# The velocity's range is some 2 x 0.3 around 0: the tolerance 1e-3 of it.
if(CMAKE_MATCH_1 LESS 1e-4 OR CMAKE_MATCH_1 GREATER 1e-2)
  message(FATAL_ERROR "velocity's tolerance ${CMAKE_MATCH_1} is not 1e-3 of its range")
endif()
run(${DYNAPACK} synth --vertices 2000 --frames 3 --positions-only --lossless -o ${WORK}/bare.dpk -q)
run(${DYNAPACK} info ${WORK}/bare.dpk --json)
if(NOT last_output MATCHES "\"arrays\": \\[\\]" OR NOT last_output MATCHES "\"lossless\": true")
  message(FATAL_ERROR "synth --positions-only --lossless: arrays or lossless points wrong")
endif()
refused("no point or cell array of the synthetic surface"
        ${DYNAPACK} synth --vertices 2000 --frames 3 --array-tolerance pressure=1 -o ${WORK}/x.dpk)
refused("--vertices" ${DYNAPACK} synth --vertices 5 --frames 3 -o ${WORK}/x.dpk)

# decode --format null: every frame and array decoded, nothing written,
# the rate on stderr; quiet with -q; -o needed by the other formats.
foreach(threads 1 2)
  execute_process(COMMAND ${DYNAPACK} decode ${WORK}/synth-a.dpk --format null --threads ${threads}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(rc OR NOT err MATCHES "decoded 12 frames of ${vertices} vertices and 2 arrays in [0-9.]+s: [0-9.]+ M vertices/s")
    message(FATAL_ERROR "decode --format null --threads ${threads} (exit ${rc}): ${out}${err}")
  endif()
endforeach()
execute_process(COMMAND ${DYNAPACK} decode ${WORK}/synth-a.dpk --format null -q --frames 4:8
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(rc OR NOT "${out}${err}" STREQUAL "")
  message(FATAL_ERROR "decode --format null -q printed or failed (exit ${rc}): ${out}${err}")
endif()
refused("-o OUTDIR is needed" ${DYNAPACK} decode ${WORK}/synth-a.dpk --format obj)
# A damaged frame fails the null decode as any other: it is decoded.
refused("frame 5: chunk 'FRAM' at byte [0-9]+ fails its CRC check"
        ${DYNAPACK} decode ${DATA}/damaged/frame5-payload-flipped.dpk --format null)

# Pieces: info shows them and the points they share; the threads change
# nothing in the bytes; every frame is still within the bound.
run(${DYNAPACK} encode ${WORK}/chicken-40 -o ${WORK}/p1.dpk --pieces 4 --threads 1 -q)
run(${DYNAPACK} encode ${WORK}/chicken-40 -o ${WORK}/p2.dpk --pieces 4 --threads 2 -q)
file(SHA256 ${WORK}/p1.dpk one_thread)
file(SHA256 ${WORK}/p2.dpk two_threads)
if(NOT one_thread STREQUAL two_threads)
  message(FATAL_ERROR "encode --pieces 4: --threads 1 and --threads 2 wrote different bytes")
endif()
# (The chicken's 41 components fill 4 pieces whole: no point is shared.)
run(${DYNAPACK} info ${WORK}/p1.dpk --json)
json_number(pieces pieces)
if(NOT pieces EQUAL 4 OR NOT last_output MATCHES "\"version\": \"2.10\"")
  message(FATAL_ERROR "a 4-piece chicken shows ${pieces} pieces")
endif()
run(${DYNAPACK} compare ${WORK}/chicken-40 ${WORK}/p1.dpk --json)
if(NOT last_output MATCHES "\"within_bound\": true" OR NOT last_output MATCHES "\"connectivity_identical\": true")
  message(FATAL_ERROR "compare: a 4-piece file is above the bound or lost its connectivity")
endif()
run(${DYNAPACK} decode ${WORK}/p1.dpk --format null --threads 2)
run(${DYNAPACK} encode ${WORK}/chicken-40 -o ${WORK}/one.dpk -q)
run(${DYNAPACK} info ${WORK}/one.dpk --json)
if(NOT last_output MATCHES "\"pieces\": 1, \"shared_points\": 0")
  message(FATAL_ERROR "a file of one piece does not say so")
endif()
# One component cut in 4: the points on the cuts are in two pieces or more.
run(${DYNAPACK} synth --vertices 3000 --frames 4 --pieces 4 --threads 2 -o ${WORK}/synth-pieces.dpk -q)
run(${DYNAPACK} info ${WORK}/synth-pieces.dpk --json)
json_number(pieces pieces)
json_number(shared_points shared)
json_number(vertices vertices)
if(NOT pieces EQUAL 4 OR NOT shared GREATER 0 OR NOT shared LESS vertices)
  message(FATAL_ERROR "synth --pieces 4 shows ${pieces} pieces and ${shared} shared points of ${vertices}")
endif()
run(${DYNAPACK} info ${WORK}/synth-pieces.dpk)
if(NOT last_output MATCHES "pieces: +4 \\(${shared} points in more than one")
  message(FATAL_ERROR "info does not show the 4 pieces and their ${shared} shared points")
endif()
run(${DYNAPACK} decode ${WORK}/synth-pieces.dpk --format null --threads 2)
refused("--pieces" ${DYNAPACK} encode ${WORK}/chicken-40 -o ${WORK}/x.dpk --pieces 0)
refused("--pieces" ${DYNAPACK} encode ${WORK}/chicken-40 -o ${WORK}/x.dpk --pieces 5000)
refused("--threads" ${DYNAPACK} decode ${WORK}/one.dpk --format null --threads -1)
