# The Python participant client (python/flexdie, docs/protocol.md "A participant in Python"),
# copied next to the generated coupling_pb2, scene_pb2, participant_pb2 and the bodies' modules
# so that PYTHONPATH=<build>/python finds them all. Copied rather than linked: Python's byte-code caches then stay out of the source tree.
set(FLEXDIE_PYTHON_SOURCES __init__.py participant.py state_file.py)
set(flexdie_python_outputs)
foreach(file ${FLEXDIE_PYTHON_SOURCES})
  add_custom_command(
    OUTPUT ${FLEXDIE_PYTHON_DIR}/flexdie/${file}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FLEXDIE_PYTHON_DIR}/flexdie
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/flexdie/${file}
            ${FLEXDIE_PYTHON_DIR}/flexdie/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flexdie/${file}
    COMMENT "Copying python/flexdie/${file} to ${FLEXDIE_PYTHON_DIR}/flexdie")
  list(APPEND flexdie_python_outputs ${FLEXDIE_PYTHON_DIR}/flexdie/${file})
endforeach()
add_custom_target(flexdie_python ALL DEPENDS ${flexdie_python_outputs})
# Whatever needs the generated bindings (the Python participants, their tests) needs the client
# too: every add_dependencies(... flexdie_python_proto) brings it along.
add_dependencies(flexdie_python_proto flexdie_python)

if(DEFINED FLEXDIE_INSTALL_PYTHONDIR)
  install(DIRECTORY flexdie DESTINATION ${FLEXDIE_INSTALL_PYTHONDIR}
          PATTERN __pycache__ EXCLUDE)
else()
  install(DIRECTORY flexdie DESTINATION share/flexdie/python PATTERN __pycache__ EXCLUDE)
endif()
