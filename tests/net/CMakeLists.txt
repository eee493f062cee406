rsim_add_test(msgpack_numpy_test SRCS msgpack_numpy_test.cc LIBS rsim::net_codec)
rsim_add_test(loopback_server_test SRCS loopback_server_test.cc LIBS rsim::net)
