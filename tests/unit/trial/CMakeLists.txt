cohelm_test(unit_trial SOURCES metrics_test.cpp lockstep_test.cpp reference_test.cpp LIBS trial_core)
