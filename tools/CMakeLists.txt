add_executable(fixedlight fixedlight.cpp)
target_link_libraries(fixedlight PRIVATE fl_conformance CLI11::CLI11 fmt::fmt)
add_dependencies(fixedlight fl-record)

# The README's examples of the three ways in (a scene, a program, a trace), run as written.
add_test(NAME "readme: the three ways in"
         COMMAND ${CMAKE_SOURCE_DIR}/tools/readme-examples.sh ${CMAKE_BINARY_DIR})
set_tests_properties("readme: the three ways in" PROPERTIES LABELS conformance TIMEOUT 600)
