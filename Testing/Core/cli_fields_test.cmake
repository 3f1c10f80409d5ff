# The CLI on a .pvd series with point, cell and field arrays (a small cloth
# run written by dynapack-fields-bench): arrays coded lossless by default or
# within --array-tolerance, listed by info, written back by decode --format
# vtp; bad tolerances refused naming them.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)
run(${FIELDS_BENCH} --small --cases cloth --modes lossless --write-pvd ${WORK}/pvd)
set(pvd ${WORK}/pvd/cloth-1600/cloth-1600.pvd)
run(${DYNAPACK} encode ${pvd} -o ${WORK}/exact.dpk --lossless -q)
run(${DYNAPACK} encode ${pvd} -o ${WORK}/tolerant.dpk --array-tolerance velocity=rel:1e-3
    --array-tolerance "*=0.001" --max-error 0.001 -q)
run(${DYNAPACK} info ${WORK}/tolerant.dpk --json)
foreach(expected "\"name\": \"velocity\", \"association\": \"point\", \"type\": \"float32\", \"components\": 3"
                 "\"name\": \"strain\", \"association\": \"cell\"" "\"tolerance\": \"0.001\""
                 "\"name\": \"material\", \"association\": \"cell\", \"type\": \"int32\", \"components\": 1, \"tolerance\": \"lossless\"")
  string(FIND "${last_output}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "info --json lacks ${expected}")
  endif()
endforeach()
file(SIZE ${WORK}/exact.dpk exact_size)
file(SIZE ${WORK}/tolerant.dpk tolerant_size)
if(NOT tolerant_size LESS exact_size)
  message(FATAL_ERROR "tolerances gave ${tolerant_size} bytes, lossless ${exact_size}")
endif()
run(${DYNAPACK} info ${WORK}/exact.dpk)
if(NOT last_output MATCHES "velocity" OR NOT last_output MATCHES "points bit-exact")
  message(FATAL_ERROR "info does not list the arrays of a lossless file")
endif()
# The .vtp files store float32 points: lossless keeps them float32 (not
# float64, twice the bytes), and decode writes them back as such.
if(NOT last_output MATCHES "points: +float32")
  message(FATAL_ERROR "lossless turned the float32 points into another type: ${last_output}")
endif()
run(${DYNAPACK} decode ${WORK}/exact.dpk -o ${WORK}/out --format vtp --frames 0:2 -q)
file(READ ${WORK}/out/frame_0001.vtp vtp LIMIT 4000)
foreach(name velocity strain material)
  if(NOT vtp MATCHES "Name=\"${name}\"")
    message(FATAL_ERROR "decode --format vtp lost the array ${name}")
  endif()
endforeach()
if(NOT vtp MATCHES "type=\"Float32\" Name=\"Points\"")
  message(FATAL_ERROR "decode --format vtp did not write the float32 points back as Float32")
endif()
foreach(bad "nope=0.1" "velocity=abc" "=3")
  execute_process(COMMAND ${DYNAPACK} encode ${pvd} -o ${WORK}/bad.dpk --array-tolerance ${bad}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(REPLACE "=abc" "" named "${bad}")
  string(REPLACE "=0.1" "" named "${named}")
  if(NOT rc OR NOT err MATCHES "${named}" OR EXISTS ${WORK}/bad.dpk)
    message(FATAL_ERROR "--array-tolerance ${bad} was not refused naming it: ${err}")
  endif()
endforeach()
