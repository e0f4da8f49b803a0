# flexdie_coupler: interface system, contact/ties, R-minimum control, the increment loop,
# process launching and the in-process runner. flexdie-coupler is its thin main.
add_library(flexdie_coupler
  Coupler.cpp
  HistoryWriter.cpp
  InterfaceForceCorrection.cpp
  InProcessRun.cpp
  InterfaceSystem.cpp
  NodeToSegmentContact.cpp
  OutOfBalanceMonitor.cpp
  ParaViewCollection.cpp
  RigidToolSurface.cpp
  LinearTie.cpp
  ProcessLauncher.cpp
  RMinimumControl.cpp
)
target_include_directories(flexdie_coupler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_coupler PUBLIC flexdie_protocol)

add_executable(flexdie-coupler main.cpp)
# An installed coupler finds the Python modules and tools in its share/flexdie (coupler/main.cpp).
file(RELATIVE_PATH FLEXDIE_DATADIR_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/flexdie)
target_compile_definitions(flexdie-coupler PRIVATE FLEXDIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FLEXDIE_DATADIR_FROM_BIN="${FLEXDIE_DATADIR_FROM_BIN}")
target_link_libraries(flexdie-coupler PRIVATE flexdie_coupler)
