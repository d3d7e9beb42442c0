# Older publishers against today's services (issue 16): it_legacy_pub writes control/guidance
# and trial/event with the types of before_issue16.idl (before fields were appended), so the
# tests see what today's readers do with samples of an older control or trial runner, and
# with recordings made of them. Domain 26 belongs to these tests.
idlc_generate(TARGET it_legacy_types FILES before_issue16.idl WARNINGS no-implicit-extensibility)
cohelm_executable(it_legacy_pub SOURCES legacy_pub.cpp LIBS it_legacy_types CycloneDDS::ddsc)

cohelm_test(it_legacy_publishers SOURCES legacy_test.cpp LIBS haptic_console_it_bus cohelm_dds DOMAIN 26
  TIMEOUT 240)
add_dependencies(it_legacy_publishers it_legacy_pub haptic_console recorder)
