# Compiles scene files as C: each one is #included inside the body of a function of a small C file
# that includes <GL/gl.h> and <GL/glut.h>.
#
#   cmake -DCC=<c compiler> -DMODE=valid|invalid -DCORPUS_DIR=<dir> -DDATA_DIR=<dir> -DWORK_DIR=<dir>
#         -P check_scenes_compile.cmake
#
# MODE=valid: every *.scn of CORPUS_DIR and DATA_DIR/c_valid must compile.
# MODE=invalid: every *.scn of DATA_DIR/c_invalid must fail to compile (scenes the parser rejects
# and C rejects too).
cmake_minimum_required(VERSION 3.20)
foreach(var CC MODE CORPUS_DIR DATA_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_scenes_compile.cmake needs -D${var}")
  endif()
endforeach()

if(MODE STREQUAL "valid")
  file(GLOB_RECURSE scenes ${CORPUS_DIR}/*.scn ${DATA_DIR}/c_valid/*.scn)
else()
  file(GLOB_RECURSE scenes ${DATA_DIR}/c_invalid/*.scn)
endif()
list(SORT scenes)
if(NOT scenes)
  message(FATAL_ERROR "no scene files found for MODE=${MODE}")
endif()

set(flags -std=c99 -pedantic-errors -fsyntax-only
          -Werror=implicit-function-declaration -Werror=incompatible-pointer-types)
file(MAKE_DIRECTORY ${WORK_DIR})
set(failures "")
set(index 0)
foreach(scene IN LISTS scenes)
  math(EXPR index "${index} + 1")
  set(wrapper ${WORK_DIR}/scene_${index}.c)
  file(WRITE ${wrapper} "#include <GL/gl.h>\n#include <GL/glut.h>\nvoid fl_scene_body(void)\n{\n#include \"${scene}\"\n}\n")
  execute_process(COMMAND ${CC} ${flags} ${wrapper} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(MODE STREQUAL "valid" AND NOT rc EQUAL 0)
    string(APPEND failures "${scene} does not compile as C:\n${err}\n")
  elseif(MODE STREQUAL "invalid" AND rc EQUAL 0)
    string(APPEND failures "${scene} compiles as C, but should not\n")
  else()
    message(STATUS "ok: ${scene}")
  endif()
endforeach()
if(failures)
  message(FATAL_ERROR "${failures}")
endif()
list(LENGTH scenes n)
message(STATUS "${n} scene files ${MODE} as C")
