# The installed package (docs/package.md): this build installed into a temporary prefix,
# examples/cpp_participant built against it, run coupled through the installed coupler.
add_test(NAME package.install_and_example
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_package.py -v)
set_tests_properties(package.install_and_example PROPERTIES LABELS "slow;package" TIMEOUT 300
  ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR};FLEXDIE_BUILD=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
