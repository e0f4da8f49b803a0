# flexdie_proto: generated C++ for the wire protocol (coupling.proto), the scene schema
# (scene.proto, participant.proto) and the bodies of flexdie's own participants (sheet.proto,
# die.proto, spring_chain.proto). Only protocol/ links it.
protobuf_generate_cpp(FLEXDIE_PROTO_SRCS FLEXDIE_PROTO_HDRS coupling.proto participant.proto
                      scene.proto sheet.proto die.proto spring_chain.proto run_record.proto)
add_library(flexdie_proto ${FLEXDIE_PROTO_SRCS} ${FLEXDIE_PROTO_HDRS})
target_include_directories(flexdie_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(flexdie_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to keep -Wextra clean.
target_compile_options(flexdie_proto PRIVATE -w)
