# The tracked C++ files follow the root .clang-format (clang-format 14, Debian 12's clang-format
# package; another version may format differently). To fix a failure, from the source tree:
#   git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format -i --style=file
find_program(FLEXDIE_CLANG_FORMAT clang-format DOC "clang-format for the style.clang_format test")
if(FLEXDIE_CLANG_FORMAT)
  add_test(NAME style.clang_format
           COMMAND bash -c "set -o pipefail; git ls-files -z '*.cpp' '*.hpp' | xargs -0 -r '${FLEXDIE_CLANG_FORMAT}' --dry-run --Werror --style=file"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME style.clang_format
           COMMAND /bin/sh -c "echo 'no clang-format found: apt install clang-format' >&2; exit 1")
endif()
set_tests_properties(style.clang_format PROPERTIES LABELS unit TIMEOUT 120)
