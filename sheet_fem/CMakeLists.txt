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
add_library(flexdie::sheet_fem ALIAS flexdie_sheet_fem)
target_include_directories(flexdie_sheet_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(flexdie_sheet_fem PUBLIC flexdie::base PRIVATE flexdie::warnings)

# The flexdie-sheet executable (main.cpp, written with the protocol library).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp AND TARGET flexdie::protocol)
  add_executable(flexdie-sheet main.cpp)
  target_link_libraries(flexdie-sheet PRIVATE flexdie::sheet_fem flexdie::protocol flexdie::warnings)
endif()
