# dynapack-speed and dynapack-paper unpack an archive into a temporary
# folder of their own and remove it, on success and on error: nothing is
# left where they ran, nor in the temp folder (TMPDIR). With --scratch DIR
# the frames stay in DIR, for the next run.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/run ${WORK}/tmp)
include(${CMAKE_CURRENT_LIST_DIR}/cli_run.cmake)
set(in_run ${CMAKE_COMMAND} -E chdir ${WORK}/run ${CMAKE_COMMAND} -E env TMPDIR=${WORK}/tmp)

# nothing_left(WHO): the run and temp folders are empty.
function(nothing_left who)
  file(GLOB left LIST_DIRECTORIES true ${WORK}/run/* ${WORK}/tmp/*)  # * takes dot files too
  if(left)
    message(FATAL_ERROR "${who} left ${left}")
  endif()
endfunction()

run(${in_run} ${SPEED} ${CHICKEN} --runs 1)
nothing_left("dynapack-speed")
run(${in_run} ${PAPER} ${CHICKEN})
nothing_left("dynapack-paper")
file(WRITE ${WORK}/broken.tar.xz "not an archive")
refused("cannot unpack" ${in_run} ${SPEED} ${WORK}/broken.tar.xz)
nothing_left("dynapack-speed on a broken archive")
refused("cannot unpack" ${in_run} ${PAPER} ${WORK}/broken.tar.xz)
nothing_left("dynapack-paper on a broken archive")

run(${in_run} ${SPEED} ${CHICKEN} --runs 1 --scratch ${WORK}/kept)
file(GLOB kept ${WORK}/kept/*/*.obj)
list(LENGTH kept frames)
if(NOT frames EQUAL 400)
  message(FATAL_ERROR "--scratch ${WORK}/kept kept ${frames} frames, not 400")
endif()
nothing_left("dynapack-speed --scratch")
