# tests for die_efgm/ (each test names its reference and tolerance in a comment)
add_executable(test_die_efgm
  BlockCompressionTest.cpp
  CellGridNeighbourSearchTest.cpp
  DieModelTest.cpp
  GalerkinPatchTest.cpp
  LameCylinderTest.cpp
  StabilizedNodalPatchTest.cpp
  StabilizedNodalQuadratureTest.cpp
  MaterialLawTest.cpp
  MlsShapeFunctionsTest.cpp
  NodalStabilizationTest.cpp
  RigidRotationTest.cpp
)
target_link_libraries(test_die_efgm PRIVATE flexdie::die_efgm flexdie::warnings GTest::gtest_main)
gtest_discover_tests(test_die_efgm TEST_PREFIX "die." DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

# A diagnostic: the lowest eigenpairs of the die's tangent at a checkpoint (not a test).
add_executable(die_tangent_modes DieTangentModes.cpp)
target_link_libraries(die_tangent_modes PRIVATE flexdie::die_efgm flexdie::protocol flexdie::warnings)

if(TARGET benchmark::benchmark)
  add_executable(bench_die_efgm DieBenchmark.cpp)
  target_link_libraries(bench_die_efgm PRIVATE flexdie::die_efgm flexdie::protocol flexdie::warnings benchmark::benchmark
    SuiteSparse::SuiteSparse)
endif()
