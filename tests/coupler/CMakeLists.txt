add_executable(test_coupler InterfaceSystemTest.cpp NodeToSegmentContactTest.cpp ProcessLauncherTest.cpp
                            OutOfBalanceMonitorTest.cpp RMinimumControlTest.cpp)
target_link_libraries(test_coupler PRIVATE flexdie_coupler GTest::gtest_main)
gtest_discover_tests(test_coupler)
