# Fuzzing (docs/protocol.md, "Fuzzing"; ./flexdie fuzz). The entry functions are built in every
# build, and the corpus test feeds them the seeds and the regression inputs; the libFuzzer
# harnesses need FLEXDIE_FUZZ (clang, in build-fuzz/).
add_library(flexdie_fuzz_targets STATIC EnvelopeFuzzTarget.cpp SceneFuzzTarget.cpp)
target_link_libraries(flexdie_fuzz_targets PUBLIC flexdie_protocol)

add_executable(test_fuzz_corpus FuzzCorpusTest.cpp)
target_link_libraries(test_fuzz_corpus PRIVATE flexdie_fuzz_targets GTest::gtest_main)
gtest_discover_tests(test_fuzz_corpus PROPERTIES LABELS unit ENVIRONMENT "FLEXDIE_SOURCE=${PROJECT_SOURCE_DIR}")

if(FLEXDIE_FUZZ)
  foreach(harness Envelope Scene)
    string(TOLOWER ${harness} name)
    add_executable(fuzz_${name} ${harness}Fuzzer.cpp)
    target_link_libraries(fuzz_${name} PRIVATE flexdie_fuzz_targets)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
