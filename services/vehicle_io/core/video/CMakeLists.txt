# Video that fits the link: frame rate and JPEG quality from a budget and receiver reports.
cohelm_library(vehicle_io_video_core SOURCES video_budget.cpp)
