# flexdie_sheet_fem: the sheet solver library (2-node axisymmetric Mindlin shells, J2
# plasticity with the scene's hardening law). Depends on flexdie_base only; main.cpp (flexdie-sheet) adds the protocol.
add_library(flexdie_sheet_fem
  FollowerPressureLoad.cpp
  HardeningLaw.cpp
  J2PlaneStressPlasticity.cpp
  MindlinShellElement.cpp
  SchurCondensation.cpp
  SheetBody.cpp
  SheetModel.cpp
  SwiftHardening.cpp
  VoceHardening.cpp
)
target_link_libraries(flexdie_sheet_fem PUBLIC flexdie_base)

# The flexdie-sheet executable (main.cpp, written with the protocol library).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp AND TARGET flexdie_protocol)
  add_executable(flexdie-sheet main.cpp)
  target_link_libraries(flexdie-sheet PRIVATE flexdie_sheet_fem flexdie_protocol)
endif()
