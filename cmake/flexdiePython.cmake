# The Python 3 of the tests (${Python3_EXECUTABLE}): the first python3 on PATH that imports
# numpy, zmq and google.protobuf (Debian: python3-numpy, python3-zmq, python3-protobuf), so that
# an interpreter earlier on PATH without them (a pyenv shim, a bare venv) is passed over;
# -DPython3_EXECUTABLE=... chooses one explicitly.
function(flexdie_python_imports_test_modules result candidate)
  execute_process(COMMAND ${candidate} -c "import numpy, zmq, google.protobuf"
                  RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
  if(NOT status EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endfunction()

find_program(Python3_EXECUTABLE NAMES python3 VALIDATOR flexdie_python_imports_test_modules
             DOC "the Python 3 of the tests")
if(NOT Python3_EXECUTABLE)
  message(FATAL_ERROR "no python3 on PATH imports numpy, zmq and google.protobuf, which the "
                      "tests need: install them (Debian: apt install python3-numpy python3-zmq "
                      "python3-protobuf) or name an interpreter with -DPython3_EXECUTABLE=...")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
