rsim_add_test(policies_test SRCS policies_test.cc LIBS rsim::policies)
