cohelm_test(unit_dds_security SOURCES security_test.cpp LIBS cohelm_dds)
