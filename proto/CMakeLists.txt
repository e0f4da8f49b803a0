# flexdie_proto: generated C++ for the wire protocol (coupling.proto), the scene schema
# (scene.proto, participant.proto) and the bodies of flexdie's own participants (sheet.proto,
# die.proto, spring_chain.proto). Only protocol/ links it.
protobuf_generate_cpp(FLEXDIE_PROTO_SRCS FLEXDIE_PROTO_HDRS coupling.proto participant.proto
                      scene.proto sheet.proto die.proto spring_chain.proto run_record.proto)
add_library(flexdie_proto ${FLEXDIE_PROTO_SRCS} ${FLEXDIE_PROTO_HDRS})
add_library(flexdie::proto ALIAS flexdie_proto)
set_target_properties(flexdie_proto PROPERTIES EXPORT_NAME proto)  # flexdie::proto when installed
target_include_directories(flexdie_proto PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                                                $<INSTALL_INTERFACE:${FLEXDIE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexdie_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to keep -Wextra clean.
target_compile_options(flexdie_proto PRIVATE -w)
