# The codec's limits that the VTK writer and the ParaView panel show (the
# ranges of QuantizationBits, ReferenceWindow and NumberOfPieces), read from Core's public
# header, where they are defined once.
file(STRINGS "${PROJECT_SOURCE_DIR}/Core/include/dynapack/dynapack.h" _dynapack_limits
  REGEX "^constexpr [a-z0-9_]+ kMax(Bits|ReferenceWindow|Pieces) = [0-9]+;")
foreach(_line IN LISTS _dynapack_limits)
  string(REGEX MATCH "kMax(Bits|ReferenceWindow|Pieces) = ([0-9]+)" _match "${_line}")
  if(CMAKE_MATCH_1 STREQUAL "Bits")
    set(DYNAPACK_MAX_BITS ${CMAKE_MATCH_2})
  elseif(CMAKE_MATCH_1 STREQUAL "Pieces")
    set(DYNAPACK_MAX_PIECES ${CMAKE_MATCH_2})
  else()
    set(DYNAPACK_MAX_REFERENCE_WINDOW ${CMAKE_MATCH_2})
  endif()
endforeach()
if(NOT DYNAPACK_MAX_BITS OR NOT DYNAPACK_MAX_REFERENCE_WINDOW OR NOT DYNAPACK_MAX_PIECES)
  message(FATAL_ERROR "kMaxBits, kMaxReferenceWindow or kMaxPieces not found in Core/include/dynapack/dynapack.h")
endif()
