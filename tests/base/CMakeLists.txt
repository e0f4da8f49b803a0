add_executable(test_base DenseSolverTest.cpp SparseSolverTest.cpp StateFileTest.cpp VtkPolyDataTest.cpp)
target_link_libraries(test_base PRIVATE flexdie::base flexdie::warnings GTest::gtest_main)
gtest_discover_tests(test_base PROPERTIES LABELS unit)
