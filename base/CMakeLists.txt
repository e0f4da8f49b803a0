# flexdie_base: plain C++ shared by every process (no ZeroMQ, no protobuf).
add_library(flexdie_base
  DenseSolver.cpp
  Error.cpp
  GaussLegendreRule.cpp
  ParticipantResponder.cpp
  ProcessMemory.cpp
  SparseSolver.cpp
  StateArchive.cpp
  StateFile.cpp
  SupernodalCholesky.cpp
  VtkPolyData.cpp
)
add_library(flexdie::base ALIAS flexdie_base)
set_target_properties(flexdie_base PROPERTIES EXPORT_NAME base)  # flexdie::base when installed
target_include_directories(flexdie_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:${FLEXDIE_INSTALL_INCLUDEDIR}>)
target_compile_features(flexdie_base PUBLIC cxx_std_20)
target_link_libraries(flexdie_base PUBLIC Eigen3::Eigen SuiteSparse::SuiteSparse LAPACK::LAPACK
                                    PRIVATE $<BUILD_INTERFACE:flexdie::warnings>)
