# Integration tests: real multi-process runs, each with its own scene file (tests/integration/
# scenes/), plus the in-process and monolithic comparisons.
add_executable(test_integration ExactnessTest.cpp EquilibriumIterationTest.cpp)
target_compile_definitions(test_integration PRIVATE
  FLEXDIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXDIE_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(test_integration PRIVATE flexdie_coupler flexdie_fixtures GTest::gtest_main)
add_dependencies(test_integration flexdie-coupler flexdie-spring-chain flexdie_python_proto)
gtest_discover_tests(test_integration PROPERTIES TIMEOUT 120)

# The same for a coupled forming scene: the real sheet and die classes in one process against
# their executables.
add_executable(test_coupled_identity CoupledRunIdentityTest.cpp)
target_compile_definitions(test_coupled_identity PRIVATE
  FLEXDIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXDIE_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(test_coupled_identity PRIVATE flexdie_coupler flexdie_sheet_fem
  flexdie_die_efgm GTest::gtest_main)
add_dependencies(test_coupled_identity flexdie-coupler flexdie-sheet flexdie-die)
gtest_discover_tests(test_coupled_identity PROPERTIES TIMEOUT 120)

# Failure behaviour and the launcher, driven from Python (Debian's /usr/bin/python3).
foreach(name failures launcher hydraulic_bulge coupled_checks hard_cases full_scene_a usage python_die restart)
  add_test(NAME integration.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py -v)
  set_tests_properties(integration.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endforeach()
# The full scene A to h = 30 takes about 1 min here; its guard against a hang is longer.
set_tests_properties(integration.full_scene_a PROPERTIES TIMEOUT 600)

# The minimal Python participant (examples/python) coupled with the C++ chain, against the
# closed form of series springs.
add_test(NAME integration.python_example
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_python_example.py -v)
set_tests_properties(integration.python_example PROPERTIES TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python")

# Benchmark (not in CTest): in-process against three processes on a coupled scene.
if(TARGET benchmark::benchmark)
  add_executable(bench_coupled_run CoupledRunBenchmark.cpp)
  target_compile_definitions(bench_coupled_run PRIVATE
    FLEXDIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FLEXDIE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(bench_coupled_run PRIVATE flexdie_coupler flexdie_sheet_fem flexdie_die_efgm
    benchmark::benchmark)
  add_dependencies(bench_coupled_run flexdie-coupler flexdie-sheet flexdie-die)
endif()
