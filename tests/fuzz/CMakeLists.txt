# libFuzzer targets over the manifest layer (RSIM_FUZZ=ON, clang only; see docs/reliability.md).
# rsim::manifest itself is built with RSIM_SANITIZE=address;undefined (cmake/RsimFuzz.cmake).
# And over the ONNX layer: the .npy reader and the model loader + graph compiler (rsim::nn), and
# the msgpack-numpy decoder that reads policy servers' replies (rsim::net_codec).
foreach(_target manifest_fuzzer robot_fuzzer suite_fuzzer npy_fuzzer onnx_model_fuzzer
                msgpack_fuzzer)
  add_executable(${_target} ${_target}.cc)
  rsim_target_defaults(${_target})
  target_compile_options(${_target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  if(_target MATCHES "^(npy|onnx_model)_fuzzer$")
    target_link_libraries(${_target} PRIVATE rsim::nn)
  elseif(_target STREQUAL "msgpack_fuzzer")
    target_link_libraries(${_target} PRIVATE rsim::net_codec)
  else()
    target_link_libraries(${_target} PRIVATE rsim::manifest)
  endif()
  # Regression: every committed seed runs once (no mutation) as part of ctest.
  string(REPLACE "_fuzzer" "" _corpus ${_target})
  add_test(NAME ${_target}_corpus
           COMMAND ${_target} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_corpus})
  set_tests_properties(${_target}_corpus PROPERTIES LABELS "fuzz" TIMEOUT 120)
endforeach()
