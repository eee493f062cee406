rsim_add_test(manifest_test SRCS manifest_test.cc LIBS rsim::manifest)
rsim_add_test(yaml_document_test SRCS yaml_document_test.cc LIBS rsim::manifest)
rsim_add_test(robot_description_test SRCS robot_description_test.cc LIBS rsim::manifest)
rsim_add_test(suite_test SRCS suite_test.cc LIBS rsim::manifest)
