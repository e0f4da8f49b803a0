add_executable(test_coupler CouplerStateTest.cpp InterfaceSystemTest.cpp LinearTieTest.cpp
                            LocalParticipantTest.cpp
                            NodeToSegmentContactTest.cpp OutOfBalanceMonitorTest.cpp
                            OutOfBalanceStepLimitTest.cpp
                            PenaltyCoulombLawTest.cpp ProcessLauncherTest.cpp
                            RigidToolSurfaceTest.cpp RMinimumControlTest.cpp)
target_link_libraries(test_coupler PRIVATE flexdie::coupler flexdie::fixtures flexdie::sheet_fem
                                           flexdie::die_efgm flexdie::warnings GTest::gtest_main)
gtest_discover_tests(test_coupler PROPERTIES LABELS unit ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR}")

# The coupling scheme does not see the wire format: no file of coupler/ includes a generated
# protobuf header or names a wire:: type (flexdie_coupling cannot, it has no protobuf on its
# include path; this covers main.cpp and InProcessRun.cpp too).
add_test(NAME coupler.no_wire_format
         COMMAND /bin/sh -c "! grep -nE '[.]pb[.]h|wire::|google/protobuf' ${PROJECT_SOURCE_DIR}/coupler/*")
set_tests_properties(coupler.no_wire_format PROPERTIES LABELS unit)
