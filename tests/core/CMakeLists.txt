rsim_add_test(confined_folder_test SRCS confined_folder_test.cc LIBS rsim::core)
rsim_add_test(error_test SRCS error_test.cc LIBS rsim::core)
