# flexdie_die_efgm: the flexible-die solver library (axisymmetric element-free Galerkin).
# Depends on flexdie_base only; main.cpp (flexdie-die) adds the protocol.
add_library(flexdie_die_efgm
  BackgroundCellQuadrature.cpp
  StabilizedNodalQuadrature.cpp
  CellGridNeighbourSearch.cpp
  EfgSolidBody.cpp
  FixedPatternAssembler.cpp
  DieCondensation.cpp
  DieMaterialFactory.cpp
  DieModel.cpp
  DieNodalOutput.cpp
  HypoelasticJaumann.cpp
  MlsShapeFunctions.cpp
  MooneyRivlin.cpp
  NodalStabilization.cpp
  NodeCloud.cpp
  PenaltyConstraints.cpp
  ProjectionCell.cpp
  UpdatedLagrangianWeakForm.cpp
)
add_library(flexdie::die_efgm ALIAS flexdie_die_efgm)
target_include_directories(flexdie_die_efgm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_die_efgm PUBLIC flexdie::base PRIVATE flexdie::warnings)

# The flexdie-die executable (main.cpp, written with the protocol library).
add_executable(flexdie-die main.cpp)
target_link_libraries(flexdie-die PRIVATE flexdie::die_efgm flexdie::protocol flexdie::warnings)
