cohelm_library(trial_core SOURCES core/metrics.cpp core/schedule.cpp core/lockstep.cpp
  PUBLIC_LIBS cohelm_scenario control_core haptic_console_core vehicle_io_sim_core vehicle_io_render_core vision_core)
cohelm_executable(trial SOURCES main.cpp trial_node.cpp trial_live.cpp trial_io.cpp
  LIBS trial_core control_config vehicle_io_config haptic_console_config cohelm_runtime cohelm_dds)
target_compile_definitions(trial PRIVATE COHELM_VERSION="${PROJECT_VERSION}")
