# tests for sheet_fem/ (GoogleTest; each test names its reference and tolerance).
add_executable(test_sheet_fem
  BreakdownTest.cpp
  ClampedPlateTest.cpp
  CondensationTest.cpp
  HardeningLawTest.cpp
  HydraulicBulgeTest.cpp
  MaterialLawTest.cpp
  RigidMotionTest.cpp
  StepLimitTest.cpp
  ShellElementTest.cpp
)
target_link_libraries(test_sheet_fem PRIVATE flexdie::sheet_fem flexdie::warnings GTest::gtest_main)
target_include_directories(test_sheet_fem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(test_sheet_fem TEST_PREFIX "sheet." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Optional benchmark (Google Benchmark): build/bin/bench_sheet_fem.
if(TARGET benchmark::benchmark)
  add_executable(bench_sheet_fem SheetBenchmark.cpp)
  target_link_libraries(bench_sheet_fem PRIVATE flexdie::sheet_fem flexdie::warnings benchmark::benchmark)
  target_include_directories(bench_sheet_fem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
