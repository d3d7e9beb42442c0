cohelm_test(unit_recorder SOURCES mcap_writer_test.cpp mcap_reader_test.cpp LIBS recorder_core)
