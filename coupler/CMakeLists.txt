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
  ParaViewCollection.cpp
  PenaltyCoulombLaw.cpp
  ProgressLine.cpp
  RigidToolSurface.cpp
  RMinimumControl.cpp
  RunStatistics.cpp
  WorkerThread.cpp
)
target_include_directories(flexdie_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_coupling PUBLIC flexdie_base Threads::Threads)

# flexdie_coupler: the coupling scheme wired to its participants: process launching and the
# in-process runner (local participants, or remote ones over channels). flexdie-coupler is its
# thin main.
add_library(flexdie_coupler
  InProcessRun.cpp
  ProcessLauncher.cpp
)
target_include_directories(flexdie_coupler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_coupler PUBLIC flexdie_coupling flexdie_protocol)

add_executable(flexdie-coupler main.cpp)
# An installed coupler finds the Python modules and tools in its share/flexdie (coupler/main.cpp).
file(RELATIVE_PATH FLEXDIE_DATADIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/flexdie)
target_compile_definitions(flexdie-coupler PRIVATE FLEXDIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FLEXDIE_DATADIR_FROM_BIN="${FLEXDIE_DATADIR_FROM_BIN}")
target_link_libraries(flexdie-coupler PRIVATE flexdie_coupler)
