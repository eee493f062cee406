rsim_add_test(confined_folder_test SRCS confined_folder_test.cc LIBS rsim::core)
rsim_add_test(error_test SRCS error_test.cc LIBS rsim::core)
rsim_add_test(numpy_random_test SRCS numpy_random_test.cc LIBS rsim::core nlohmann_json::nlohmann_json)
