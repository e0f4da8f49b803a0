# Integration tests: real multi-process runs, each with its own scene file (tests/integration/
# scenes/), plus the in-process and monolithic comparisons.
add_executable(test_integration ExactnessTest.cpp EquilibriumIterationTest.cpp)
target_link_libraries(test_integration PRIVATE flexdie::coupler flexdie::fixtures flexdie::warnings
  GTest::gtest_main)
add_dependencies(test_integration flexdie-coupler flexdie-spring-chain flexdie_python_proto)
gtest_discover_tests(test_integration PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR}")

# The same for a coupled forming scene: the real sheet and die classes in one process against
# their executables.
add_executable(test_coupled_identity CoupledRunIdentityTest.cpp)
target_link_libraries(test_coupled_identity PRIVATE flexdie::coupler flexdie::sheet_fem
  flexdie::die_efgm flexdie::warnings GTest::gtest_main)
add_dependencies(test_coupled_identity flexdie-coupler flexdie-sheet flexdie-die)
gtest_discover_tests(test_coupled_identity PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR}")

# Failure behaviour, the launcher and the coupled runs, driven from Python: label integration
# for the coarse scenes and stand-ins, slow for the full scenes and the hard cases.
set(flexdie_python_integration failures launcher coupled_checks usage python_die)
set(flexdie_python_slow hydraulic_bulge hard_cases full_scene_a)
foreach(name ${flexdie_python_integration} ${flexdie_python_slow})
  set(label integration)
  if(name IN_LIST flexdie_python_slow)
    set(label slow)
  endif()
  add_test(NAME integration.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py -v)
  set_tests_properties(integration.${name} PROPERTIES LABELS ${label} TIMEOUT 300
    ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endforeach()
# Checkpoint and restart, one CTest test per group of test_restart.py's classes so that they
# run side by side: scene A's kills and refusals with the spring chains' (restart), scene A's
# branches (restart_branch), scene B's kills (restart_scene_b).
foreach(part "restart;Restart PythonParticipantRestart" "restart_branch;BranchingRestart"
             "restart_scene_b;RestartSceneB")
  list(GET part 0 name)
  list(GET part 1 classes)
  separate_arguments(classes)
  add_test(NAME integration.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_restart.py -v ${classes})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT 300
    ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endforeach()
# The full scene A to h = 30 takes about 1 min here; its guard against a hang is longer.
set_tests_properties(integration.full_scene_a PROPERTIES TIMEOUT 600)

# The minimal Python participant (examples/python) coupled with the C++ chain, against the
# closed form of series springs.
add_test(NAME integration.python_example
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_example.py -v)
set_tests_properties(integration.python_example PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "FLEXDIE_BIN=${PROJECT_BINARY_DIR}/bin;FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python")

# Benchmark (not in CTest): in-process against three processes on a coupled scene.
if(TARGET benchmark::benchmark)
  add_executable(bench_coupled_run CoupledRunBenchmark.cpp)
    target_link_libraries(bench_coupled_run PRIVATE flexdie::coupler flexdie::sheet_fem
    flexdie::die_efgm flexdie::warnings benchmark::benchmark)
  add_dependencies(bench_coupled_run flexdie-coupler flexdie-sheet flexdie-die)
endif()
