# flexdie_protocol: the shared base of every process that talks: channels (ZeroMQ, in-memory),
# message checks and conversions, the participant client, the coupler's remote participants and
# their handshake, the scene loader and run.json. The only library that includes ZeroMQ or
# protobuf headers.
add_library(flexdie_protocol
  Channel.cpp
  InprocChannel.cpp
  MessageCheck.cpp
  MessageConversion.cpp
  ParticipantAdmission.cpp
  ParticipantClient.cpp
  ParticipantProcess.cpp
  RemoteParticipant.cpp
  RunRecordWriter.cpp
  SceneLoader.cpp
  WireConversion.cpp
  ZmqChannel.cpp
)
add_library(flexdie::protocol ALIAS flexdie_protocol)
set_target_properties(flexdie_protocol PROPERTIES EXPORT_NAME protocol)  # flexdie::protocol
target_include_directories(flexdie_protocol PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:${FLEXDIE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexdie_protocol PUBLIC flexdie_base flexdie_proto cppzmq Threads::Threads)

# Python bindings of the wire schema, for participants written in Python.
set(FLEXDIE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
add_custom_command(
  OUTPUT ${FLEXDIE_PYTHON_DIR}/coupling_pb2.py ${FLEXDIE_PYTHON_DIR}/scene_pb2.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FLEXDIE_PYTHON_DIR}
  COMMAND protobuf::protoc --python_out=${FLEXDIE_PYTHON_DIR} -I ${PROJECT_SOURCE_DIR}/proto
          ${PROJECT_SOURCE_DIR}/proto/coupling.proto ${PROJECT_SOURCE_DIR}/proto/scene.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/coupling.proto ${PROJECT_SOURCE_DIR}/proto/scene.proto)
add_custom_target(flexdie_python_proto ALL DEPENDS ${FLEXDIE_PYTHON_DIR}/coupling_pb2.py)
