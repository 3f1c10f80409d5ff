# The CLI on inputs it must refuse, or once read wrongly (issue 11, items
# 3 to 5): face indices of 2^32 or more, later frames with other faces, an
# empty OBJ, steps beyond the quantization range, non-finite coordinates;
# and the temporary files a killed encode leaves.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)

# frames(NAME TEXT...): writes ${WORK}/NAME/0.obj, 1.obj, ... one per TEXT.
function(frames name)
  set(index 0)
  foreach(text ${ARGN})
    file(WRITE ${WORK}/${name}/${index}.obj "${text}")
    math(EXPR index "${index} + 1")
  endforeach()
endfunction()

set(square "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n")
frames(square "${square}f 1 2 3\nf 2 4 3\n")
run(${DYNAPACK} encode ${WORK}/square -o ${WORK}/square.dpk -q)

# 3. OBJ input. 4294967299 is 3 modulo 2^32: it once read as f 1 2 3, and
# compare agreed for it read the original the same way.
frames(wrap "${square}f 1 2 4294967299\nf 2 4 3\n")
refused("wrap/0.obj' line 5: face index 4294967299 is beyond the file's 4 vertices"
        ${DYNAPACK} encode ${WORK}/wrap -o ${WORK}/out.dpk)
refused("line 5: face index 4294967299" ${DYNAPACK} compare ${WORK}/wrap ${WORK}/square.dpk)
frames(reversed "${square}f 1 2 3\nf 2 4 3\n" "${square}f 1 2 3\nf 2 3 4\n")
refused("reversed/1.obj' line 6: face 1 \\(f 2 3 4\\) differs from the first frame's \\(f 2 4 3\\)"
        ${DYNAPACK} encode ${WORK}/reversed -o ${WORK}/out.dpk -q)
# Also when --max-error skips the scan of the frames.
refused("reversed/1.obj' line 6: face 1" ${DYNAPACK} encode ${WORK}/reversed -o ${WORK}/out.dpk --max-error 0.01 -q)
file(WRITE ${WORK}/empty/0.obj "")
refused("empty/0.obj' holds no vertices" ${DYNAPACK} encode ${WORK}/empty -o ${WORK}/out.dpk)

# 4. Messages. A step beyond the 2^30 range names the max error that works,
# and that one does.
refused("quantization range of 2\\^30 steps: a step of at least 9.32e-10 \\(max error 4.66e-10\\)"
        ${DYNAPACK} encode ${WORK}/square -o ${WORK}/out.dpk --max-error 1e-12)
string(REGEX MATCH "max error ([^)]+)" named "${last_error}")
run(${DYNAPACK} encode ${WORK}/square -o ${WORK}/tiny.dpk --max-error ${CMAKE_MATCH_1} -q)
frames(huge "v 0 0 0\nv 1e30 0 0\nv 0 1e30 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n")
refused("coordinate 1e\\+30 is 5e\\+32 steps of 0.002" ${DYNAPACK} encode ${WORK}/huge -o ${WORK}/out.dpk --max-error 0.001)
if(last_error MATCHES "000000")
  message(FATAL_ERROR "a number written in full: ${last_error}")
endif()
# One NaN, one numbering (0-based frames and vertices) with bits or a step.
set(strip "${square}v 2 0 0\nv 2 1 0\nv 3 0 0\nv 3 1 0\nf 1 2 3\nf 2 4 3\nf 2 5 4\nf 5 6 4\nf 5 7 6\nf 7 8 6\n")
string(REPLACE "v 3 1 0" "v 3 nan 0" strip_nan "${strip}")
frames(nan "${strip}" "${strip_nan}")
foreach(quantization "--bits;12" "--max-error;0.001")
  refused("nan/1.obj': frame 1, vertex 7: coordinate nan is not finite\n"
          ${DYNAPACK} encode ${WORK}/nan -o ${WORK}/out.dpk ${quantization} -q)
endforeach()

# 5. A killed encode's temporary file (last written long ago, no writer
# holding it) goes once a new file is committed; look-alikes stay.
file(WRITE ${WORK}/square.dpk.0badf00d.partial "killed")
file(WRITE ${WORK}/square.dpk.0badf00d.partial.keep "not a partial")
file(WRITE ${WORK}/other.dpk.0badf00d.partial "another target's")
execute_process(COMMAND touch -t 200001010000 ${WORK}/square.dpk.0badf00d.partial
                ${WORK}/square.dpk.0badf00d.partial.keep ${WORK}/other.dpk.0badf00d.partial)
run(${DYNAPACK} encode ${WORK}/square -o ${WORK}/square.dpk -q)
if(EXISTS ${WORK}/square.dpk.0badf00d.partial)
  message(FATAL_ERROR "a stale partial of square.dpk survived a new encode")
endif()
if(NOT EXISTS ${WORK}/square.dpk.0badf00d.partial.keep OR NOT EXISTS ${WORK}/other.dpk.0badf00d.partial)
  message(FATAL_ERROR "a commit removed a file that is no partial of its target")
endif()
