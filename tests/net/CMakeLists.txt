rsim_add_test(msgpack_numpy_test SRCS msgpack_numpy_test.cc LIBS rsim::net)
