# rsim::nn — rsim's own CPU executor for ONNX models: tensors, .npy files, model loading (the ONNX
# project's library and protobuf), the op registry and its Eigen kernels. Depends on rsim::core
# only; sim does not use it, policies and eval do.
add_library(rsim_nn
  conformance.cc
  executor.cc
  executor_fingerprint.cc
  graph_builder.cc
  kernel.cc
  kernel_path.cc
  model.cc
  npy.cc
  proto_tensor.cc
  tensor.cc
  ops/batch_norm.cc
  ops/common.cc
  ops/conv.cc
  ops/elementwise.cc
  ops/linalg.cc
  ops/normalization.cc
  ops/pool.cc
  ops/reduce.cc
  ops/registry.cc
  ops/resize.cc
  ops/sgemm.cc
  ops/shape.cc
  ops/spatial.cc
  ops/vector_math.cc
  ops/window.cc
)
add_library(rsim::nn ALIAS rsim_nn)
rsim_target_defaults(rsim_nn)
target_link_libraries(rsim_nn PUBLIC rsim::core onnx_proto PRIVATE Eigen3::Eigen onnx
                                     protobuf::libprotobuf)
# GCC 12's -O2 vectorises only loops that need no run-time checks. A kernel's output may alias its
# input (elementwise ops run in place), so most of their loops stayed scalar: act-aloha's
# broadcast Mul over 16 x 12288 floats took 85 us, 21 with this. The dynamic cost model lets them
# be vectorised behind an overlap check. GCC never reorders a float sum to vectorise it (no
# -ffast-math), so each result keeps its bits: the executor's fingerprint is unchanged. (Clang,
# which the sanitizer build uses, vectorises behind such checks at -O2 already.)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(rsim_nn PRIVATE -fvect-cost-model=dynamic)
endif()
