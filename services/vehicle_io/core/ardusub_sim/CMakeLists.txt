#The ArduSub stand - in 's vehicle side: the simulator' s hull behind ArduSub's MAVLink
#behaviour.Pure, no sockets.
cohelm_library(vehicle_io_ardusub_sim_core SOURCES stand_in.cpp PUBLIC_LIBS vehicle_io_sim_core
                   vehicle_io_mavlink_core cohelm_geometry)
