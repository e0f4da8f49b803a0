# flexdie_protocol: the shared base of every process that talks: channels (ZeroMQ, in-memory),
# message checks and conversions, the participant client, the coupler's remote participants and
# their handshake, the scene loader, the readers of the bodies of flexdie's own participants and
# run.json. The only library that includes ZeroMQ or protobuf headers.
add_library(flexdie_protocol
  Channel.cpp
  DieBlock.cpp
  InprocChannel.cpp
  MessageCheck.cpp
  MessageConversion.cpp
  MessageSizeLimit.cpp
  ParticipantAdmission.cpp
  ParticipantClient.cpp
  ParticipantProcess.cpp
  RemoteParticipant.cpp
  RunRecordWriter.cpp
  RunToken.cpp
  SceneBranch.cpp
  SceneLoader.cpp
  SceneReader.cpp
  SheetBlock.cpp
  SpringChainBlock.cpp
  WireConversion.cpp
  ZmqChannel.cpp
)
add_library(flexdie::protocol ALIAS flexdie_protocol)
set_target_properties(flexdie_protocol PROPERTIES EXPORT_NAME protocol)  # flexdie::protocol
target_include_directories(flexdie_protocol PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:${FLEXDIE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexdie_protocol PUBLIC flexdie::base flexdie::proto cppzmq Threads::Threads
                                        PRIVATE $<BUILD_INTERFACE:flexdie::warnings>)

# Python bindings of the wire schema, the scene schema and the bodies, for participants written in
# Python.
set(FLEXDIE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set(flexdie_python_protos coupling participant scene sheet die spring_chain)
set(flexdie_python_proto_files)
set(flexdie_python_proto_outputs)
foreach(name ${flexdie_python_protos})
  list(APPEND flexdie_python_proto_files ${PROJECT_SOURCE_DIR}/proto/${name}.proto)
  list(APPEND flexdie_python_proto_outputs ${FLEXDIE_PYTHON_DIR}/${name}_pb2.py)
endforeach()
add_custom_command(
  OUTPUT ${flexdie_python_proto_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FLEXDIE_PYTHON_DIR}
  COMMAND protobuf::protoc --python_out=${FLEXDIE_PYTHON_DIR} -I ${PROJECT_SOURCE_DIR}/proto
          ${flexdie_python_proto_files}
  DEPENDS ${flexdie_python_proto_files})
add_custom_target(flexdie_python_proto ALL DEPENDS ${flexdie_python_proto_outputs})
