# RSIM_FUZZ=ON: libFuzzer targets (tests/fuzz). They need clang, and the rsim libraries they link
# must carry the same ASan+UBSan instrumentation, so RSIM_SANITIZE defaults to address;undefined.
if(RSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RSIM_FUZZ=ON needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14); got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(RSIM_SANITIZE STREQUAL "")
    set(RSIM_SANITIZE "address;undefined" CACHE STRING
        "Sanitizers to build with: '', 'address;undefined' or 'thread'" FORCE)
  elseif(NOT RSIM_SANITIZE STREQUAL "address;undefined")
    message(FATAL_ERROR "RSIM_FUZZ=ON needs RSIM_SANITIZE=address;undefined; got '${RSIM_SANITIZE}'")
  endif()
endif()
