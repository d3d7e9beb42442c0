#The MAVLink v2 codec(messages, framing, parser) : pure, no sockets.Shared by the
#mavlink backend of vehicle_io and the ArduSub stand - in.
cohelm_library(
    vehicle_io_mavlink_core SOURCES messages.cpp codec.cpp ardusub.cpp stick_map.cpp gcs_session.cpp)
