# Python unit tests of tools/analysis (cohelm_analysis) and the CLIs tools/analyze.py and
# tools/questionnaire.py. Nothing to build; Debian's python3 with numpy/scipy/matplotlib.
add_test(NAME unit_analysis
  COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -v)
# tools/analysis holds the package; tools is listed as well so that either import root works.
set_tests_properties(unit_analysis PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/analysis:${PROJECT_SOURCE_DIR}/tools;MPLBACKEND=Agg"
  TIMEOUT 120)
