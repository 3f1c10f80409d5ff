# Test fixture: unpacks the chicken OBJ frames and encodes them with the CLI
# into WORK/chicken.dpk, for the README examples.
#   cmake -DARCHIVE=... -DWORK=... -DDYNAPACK=... -P prepare_chicken.cmake
file(MAKE_DIRECTORY "${WORK}")
if(NOT EXISTS "${WORK}/unpacked.stamp")
  execute_process(COMMAND "${CMAKE_COMMAND}" -E tar xJf "${ARCHIVE}"
    WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "cannot unpack ${ARCHIVE}: ${result}")
  endif()
  file(WRITE "${WORK}/unpacked.stamp" "${ARCHIVE}\n")
endif()
# The archive's folder (chickenCrossing/ or chicken-40/) holds 1.obj.
file(GLOB_RECURSE first_frames "${WORK}/*/1.obj")
list(LENGTH first_frames count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "expected one folder with 1.obj in ${WORK}, found: ${first_frames}")
endif()
get_filename_component(frames "${first_frames}" DIRECTORY)
execute_process(COMMAND "${DYNAPACK}" encode "${frames}" -o "${WORK}/chicken.dpk" -q
  RESULT_VARIABLE result)
if(NOT result EQUAL 0 OR NOT EXISTS "${WORK}/chicken.dpk")
  message(FATAL_ERROR "dynapack encode failed: ${result}")
endif()
