add_executable(test_protocol ChannelTest.cpp MessageSizeLimitTest.cpp ParticipantClientTest.cpp
                             RemoteParticipantTest.cpp SceneLoaderTest.cpp)
target_link_libraries(test_protocol PRIVATE flexdie::protocol flexdie::warnings GTest::gtest_main)
gtest_discover_tests(test_protocol PROPERTIES LABELS unit ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR}")

# The Python participant client (python/flexdie) against a fake coupler.
add_test(NAME protocol.python_client
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_client.py -v)
set_tests_properties(protocol.python_client PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_BINARY_DIR}/python")

# Benchmark (not in CTest): the ZeroMQ round trip under the three-process run (docs/performance.md).
if(TARGET benchmark::benchmark)
  add_executable(bench_zmq_round_trip ZmqRoundTripBenchmark.cpp)
  target_link_libraries(bench_zmq_round_trip PRIVATE cppzmq flexdie::warnings benchmark::benchmark)
endif()
