# The CLI on finished files that are damaged: an error naming the first
# damaged frame, unless --salvage, which writes what is intact and says
# exactly what is lost; info --verify checks every frame's CRC.
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(length ${DATA}/damaged/frame3-length-flipped.dpk)
set(payload ${DATA}/damaged/frame5-payload-flipped.dpk)

# salvaged(FILE DIR PATTERN FRAMES): decode --salvage succeeds, says PATTERN
# and writes FRAMES frames.
function(salvaged file dir pattern frames)
  execute_process(COMMAND ${DYNAPACK} decode ${file} -o ${dir} --salvage -q RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "salvage of ${file}: exit ${rc}, '${err}'")
  endif()
  file(GLOB kept ${dir}/*.obj)
  list(LENGTH kept n)
  if(NOT n EQUAL frames)
    message(FATAL_ERROR "salvage of ${file} kept ${n} frames, not ${frames}")
  endif()
endfunction()

refused("frame 3 of 8 is damaged.*--salvage" ${DYNAPACK} decode ${length} -o ${WORK}/length -q)
refused("frame 3 of 8 is damaged" ${DYNAPACK} info ${length})
salvaged(${length} ${WORK}/length "salvaged: frame 3 of 8 is damaged.*frames 3\\.\\.7 are lost" 3)

refused("frame 5 of 8 is damaged" ${DYNAPACK} info --verify ${payload})
refused("frame 5: chunk 'FRAM' at byte [0-9]+ fails its CRC check" ${DYNAPACK} info ${payload})
# Found when decoding reaches it (opening reads no frame payload): an error.
execute_process(COMMAND ${DYNAPACK} decode ${payload} -o ${WORK}/payload -q RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc OR NOT err MATCHES "frame 5: chunk 'FRAM' at byte [0-9]+ fails its CRC check")
  message(FATAL_ERROR "decode of ${payload}: exit ${rc}, '${err}'")
endif()
salvaged(${payload} ${WORK}/salvaged "frame 5 of 8 is damaged.*frames 5\\.\\.7 are lost" 5)

run(${DYNAPACK} info --verify ${DATA}/golden-space.dpk)
