# A participant built outside flexdie's tree, against its installed package (docs/package.md):
#   cmake --install BUILD --prefix PREFIX                  # flexdie, once
#   cmake -S examples/cpp_participant -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example                           # -> build-example/example-spring-chain
# flexdie::protocol brings the headers, the libraries and their dependencies (C++20 included).
cmake_minimum_required(VERSION 3.25)
project(flexdie_cpp_participant LANGUAGES CXX)

find_package(flexdie 0.1 REQUIRED)

add_executable(example-spring-chain main.cpp)
target_link_libraries(example-spring-chain PRIVATE flexdie::protocol)
