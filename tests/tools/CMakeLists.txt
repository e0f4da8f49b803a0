# The tools: the CalculiX reference (tools/flexdie_reference.py), driven from Python.
add_test(NAME tools.reference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_reference.py -v)
set_tests_properties(tools.reference PROPERTIES TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tools")
add_test(NAME tools.bench
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench.py -v)
set_tests_properties(tools.bench PROPERTIES TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tools")
