# The compose deployment in containers (podman + docker-compose, rootful): the image (a
# fixture: built when the build context changed, else found by its hash), the containerised
# demo, the restart policy, Ctrl-C on the demo. Domains 80 (demo), 81 (restart) and 82
# (interrupt) are this folder's. Label
# `containers`: `ctest -L containers` runs just these; COHELM_CONTAINER_TESTS=skip skips them.
set(_ct_env "COHELM_SOURCE_DIR=${PROJECT_SOURCE_DIR};COHELM_BIN_DIR=${PROJECT_BINARY_DIR}/bin;MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/analysis")
add_test(NAME it_containers_image COMMAND /usr/bin/python3 -m unittest -v test_containers.Image
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# cold: debootstrap + both stages from scratch; warm: a hash lookup
set_tests_properties(it_containers_image PROPERTIES TIMEOUT 3600 LABELS containers
  FIXTURES_SETUP containers_image ENVIRONMENT "${_ct_env}")
foreach(t Demo:80 Restart:81 Interrupt:82)
  string(REPLACE ":" ";" t "${t}")
  list(GET t 1 _d)
  list(GET t 0 t)
  string(TOLOWER ${t} _l)
  cohelm_claim_domain(it_containers_${_l} ${_d} dom)
  add_test(NAME it_containers_${_l} COMMAND /usr/bin/python3 -m unittest -v test_containers.${t}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(it_containers_${_l} PROPERTIES TIMEOUT 600 LABELS containers RUN_SERIAL TRUE
    FIXTURES_REQUIRED containers_image ENVIRONMENT "${_ct_env};${dom}")
endforeach()
