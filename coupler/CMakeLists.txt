# flexdie_coupling: the coupling scheme: interface system, ties/contact, R-minimum, the increment
# loop and the local participant. Plain C++ on flexdie_base only: the generated protobuf headers
# are not on its include path, so the loop cannot see the wire format.
add_library(flexdie_coupling
  BreakdownDiagnosis.cpp
  CheckpointStore.cpp
  Coupler.cpp
  HistoryWriter.cpp
  InterfaceForceCorrection.cpp
  InterfaceSystem.cpp
  LinearTie.cpp
  LocalParticipant.cpp
  NodeToSegmentContact.cpp
  OutOfBalanceMonitor.cpp
  OutOfBalanceStepLimit.cpp
  ParaViewCollection.cpp
  PenaltyCoulombLaw.cpp
  ProgressLine.cpp
  RigidToolSurface.cpp
  RMinimumControl.cpp
  RunStatistics.cpp
  WorkerThread.cpp
)
add_library(flexdie::coupling ALIAS flexdie_coupling)
target_include_directories(flexdie_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_coupling PUBLIC flexdie::base Threads::Threads
                                       PRIVATE flexdie::warnings)

# flexdie_coupler: the coupling scheme wired to its participants: process launching and the
# in-process runner (local participants, or remote ones over channels). flexdie-coupler is its
# thin main.
add_library(flexdie_coupler
  InProcessRun.cpp
  ProcessLauncher.cpp
)
add_library(flexdie::coupler ALIAS flexdie_coupler)
target_include_directories(flexdie_coupler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_coupler PUBLIC flexdie::coupling flexdie::protocol
                                      PRIVATE flexdie::warnings)

add_executable(flexdie-coupler main.cpp)
# The coupler finds the Python modules and tools from its own folder (coupler/main.cpp): in
# share/flexdie of the prefix when installed, in the same place relative to BUILD/bin here.
file(RELATIVE_PATH FLEXDIE_DATADIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/flexdie)
target_compile_definitions(flexdie-coupler PRIVATE
                           FLEXDIE_DATADIR_FROM_BIN="${FLEXDIE_DATADIR_FROM_BIN}")
cmake_path(ABSOLUTE_PATH FLEXDIE_DATADIR_FROM_BIN BASE_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
           NORMALIZE OUTPUT_VARIABLE flexdie_build_datadir)
add_custom_command(
  OUTPUT ${flexdie_build_datadir}/tools/flexdie_report.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/tools/flexdie_report.py
          ${flexdie_build_datadir}/tools/flexdie_report.py
  DEPENDS ${PROJECT_SOURCE_DIR}/tools/flexdie_report.py
  COMMENT "Copying tools/flexdie_report.py to ${flexdie_build_datadir}/tools")
add_custom_target(flexdie_report_tool ALL DEPENDS ${flexdie_build_datadir}/tools/flexdie_report.py)
add_dependencies(flexdie-coupler flexdie_report_tool)
target_link_libraries(flexdie-coupler PRIVATE flexdie::coupler flexdie::warnings)
