cohelm_test(unit_recorder SOURCES mcap_writer_test.cpp LIBS recorder_core)
