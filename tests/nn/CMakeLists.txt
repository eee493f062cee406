# The ONNX node conformance data (Debian libonnx-testdata), found at run time.
set(RSIM_ONNX_NODE_DATA "/usr/share/libonnx-testdata/data/node" CACHE PATH
    "ONNX node conformance cases (test_*/model.onnx + test_data_set_N)")

rsim_add_test(nn_conformance_test SRCS conformance_test.cc LIBS rsim::nn LABELS conformance)
target_compile_definitions(nn_conformance_test PRIVATE RSIM_ONNX_NODE_DATA="${RSIM_ONNX_NODE_DATA}")

rsim_add_test(nn_torch_models_test SRCS torch_models_test.cc ../counting_allocator.cc LIBS rsim::nn)
rsim_add_test(nn_vector_math_test SRCS vector_math_test.cc LIBS rsim::nn)
rsim_add_test(nn_sgemm_test SRCS sgemm_test.cc LIBS rsim::nn)
rsim_add_test(nn_kernel_path_test SRCS kernel_path_test.cc LIBS rsim::nn)
rsim_add_test(nn_npy_test SRCS npy_test.cc LIBS rsim::nn)
rsim_add_test(nn_executor_test SRCS executor_test.cc LIBS rsim::nn onnx_proto protobuf::libprotobuf)

rsim_add_test(nn_conv_test SRCS conv_test.cc LIBS rsim::nn onnx onnx_proto protobuf::libprotobuf)
rsim_add_test(nn_conv_models_test SRCS conv_models_test.cc LIBS rsim::nn)
