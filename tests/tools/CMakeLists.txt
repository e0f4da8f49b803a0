# The tools: the CalculiX reference (tools/flexdie_reference.py), driven from Python.
add_test(NAME tools.reference
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_reference.py -v)
set_tests_properties(tools.reference PROPERTIES LABELS slow TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tools")
add_test(NAME tools.bench
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bench.py -v)
set_tests_properties(tools.bench PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tools")
add_test(NAME tools.convergence
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_convergence.py -v)
set_tests_properties(tools.convergence PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/tools")
# The scene reference (tools/flexdie_scene_docs.py): docs/scenes.md is what the doc comments of
# proto/scene.proto, participant.proto, sheet.proto, die.proto and spring_chain.proto generate
# (fails while it is stale or a comment is incomplete), and the parser's own test on inline
# schemas. Neither needs anything built.
add_test(NAME tools.scene_docs
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/flexdie_scene_docs.py --check)
add_test(NAME tools.scene_docs_parser
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_scene_docs.py -v)
set_tests_properties(tools.scene_docs tools.scene_docs_parser PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools")
