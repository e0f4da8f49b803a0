# flexdie_protocol: the shared base of every process that talks: channels (ZeroMQ, in-memory),
# message checks, the participant client, the scene loader and the readers of the bodies of
# flexdie's own participants. The only library that includes ZeroMQ or protobuf headers.
add_library(flexdie_protocol
  Channel.cpp
  DieBlock.cpp
  InprocChannel.cpp
  MessageCheck.cpp
  ParticipantClient.cpp
  ParticipantProcess.cpp
  SceneLoader.cpp
  SceneReader.cpp
  SheetBlock.cpp
  SpringChainBlock.cpp
  WireConversion.cpp
  ZmqChannel.cpp
)
target_include_directories(flexdie_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_protocol PUBLIC flexdie_base flexdie_proto cppzmq Threads::Threads)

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
