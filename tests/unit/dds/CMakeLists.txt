cohelm_test(unit_dds_security SOURCES security_test.cpp LIBS cohelm_dds)
cohelm_test(unit_dds_csv SOURCES csv_test.cpp LIBS cohelm_dds)
