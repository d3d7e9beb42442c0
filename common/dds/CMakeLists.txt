# The dds.* and topics.* keys and the topic table, without the Cyclone API: linked by the
# services' config libraries (services/<name>/<name>_config), which must not pull in DDS.
cohelm_library(cohelm_dds_config SOURCES qos_config.cpp topics.cpp PRIVATE_LIBS cohelm_config)
cohelm_library(cohelm_dds
  SOURCES error.cpp qos.cpp participant.cpp security.cpp waitset.cpp clock.cpp csv.cpp
  PUBLIC_LIBS cohelm_dds_config cohelm_msgs CycloneDDS::ddsc nlohmann_json::nlohmann_json
  PRIVATE_LIBS cohelm_config)
