# Benchmarks print figures; they are built with the project but are not tests.
foreach(area dds_roundtrip sim vision haptic mavlink security)
  add_subdirectory(${area})
endforeach()
