cohelm_library(cohelm_dds
  SOURCES error.cpp qos.cpp topics.cpp participant.cpp security.cpp waitset.cpp clock.cpp csv.cpp
  PUBLIC_LIBS cohelm_msgs CycloneDDS::ddsc nlohmann_json::nlohmann_json
  PRIVATE_LIBS cohelm_config)
