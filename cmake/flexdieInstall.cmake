# What `cmake --install BUILD --prefix PREFIX` puts where (docs/package.md), and the CMake package
# that lets a participant outside this tree link flexdie::protocol (examples/cpp_participant/).
# Included from the root CMakeLists.txt after every target exists.
include(CMakePackageConfigHelpers)
set(FLEXDIE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/flexdie)

# The libraries a participant links, exported as flexdie::base, flexdie::proto, flexdie::protocol.
install(TARGETS flexdie_base flexdie_proto flexdie_protocol EXPORT flexdieTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Their headers, included as "base/X.hpp", "protocol/X.hpp" and "coupling.pb.h".
install(DIRECTORY ${PROJECT_SOURCE_DIR}/base ${PROJECT_SOURCE_DIR}/protocol
        DESTINATION ${FLEXDIE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
# The schemas: the wire, the scene and its participant blocks, the bodies of flexdie's own
# participants (extensions of flexdie.scene.Participant) and run.json.
set(flexdie_schemas coupling participant scene sheet die spring_chain run_record)
list(TRANSFORM flexdie_schemas APPEND ".pb.h" OUTPUT_VARIABLE flexdie_schema_headers)
list(TRANSFORM flexdie_schema_headers PREPEND "${PROJECT_BINARY_DIR}/proto/")
install(FILES ${flexdie_schema_headers} DESTINATION ${FLEXDIE_INSTALL_INCLUDEDIR})

# The programs. An installed coupler finds its siblings through {bin} and the Python modules
# and tools in ../share/flexdie (coupler/main.cpp).
install(TARGETS flexdie-coupler flexdie-die flexdie-spring-chain
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET flexdie-sheet)
  install(TARGETS flexdie-sheet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The schemas, their Python bindings (python/CMakeLists.txt adds the flexdie package to the
# same folder) and the report tool the coupler runs for `output { plots: true }`.
list(TRANSFORM flexdie_schemas APPEND ".proto" OUTPUT_VARIABLE flexdie_schema_files)
list(TRANSFORM flexdie_schema_files PREPEND "${PROJECT_SOURCE_DIR}/proto/")
install(FILES ${flexdie_schema_files} DESTINATION ${FLEXDIE_INSTALL_DATADIR}/proto)
set(flexdie_python_schemas coupling participant scene sheet die spring_chain)
list(TRANSFORM flexdie_python_schemas APPEND "_pb2.py" OUTPUT_VARIABLE flexdie_python_modules)
list(TRANSFORM flexdie_python_modules PREPEND "${FLEXDIE_PYTHON_DIR}/")
install(FILES ${flexdie_python_modules} DESTINATION ${FLEXDIE_INSTALL_PYTHONDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/flexdie_report.py
        DESTINATION ${FLEXDIE_INSTALL_DATADIR}/tools)

# The CMake package: find_package(flexdie) -> flexdie::base, flexdie::proto, flexdie::protocol.
install(EXPORT flexdieTargets NAMESPACE flexdie:: DESTINATION ${FLEXDIE_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/flexdieConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/flexdieConfig.cmake
                              INSTALL_DESTINATION ${FLEXDIE_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/flexdieConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/flexdieConfig.cmake
              ${PROJECT_BINARY_DIR}/flexdieConfigVersion.cmake
        DESTINATION ${FLEXDIE_INSTALL_CMAKEDIR})
