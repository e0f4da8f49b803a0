# flexdie_base: plain C++ shared by every process (no ZeroMQ, no protobuf).
add_library(flexdie_base
  DenseSolver.cpp
  Error.cpp
  GaussLegendreRule.cpp
  ParticipantResponder.cpp
  ProcessMemory.cpp
  SparseSolver.cpp
  SupernodalCholesky.cpp
  VtkPolyData.cpp
)
target_include_directories(flexdie_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_base PUBLIC Eigen3::Eigen SuiteSparse::SuiteSparse LAPACK::LAPACK)
