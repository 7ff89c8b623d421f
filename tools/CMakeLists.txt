# The random scene generator and differential runner (fixedlight random; tools/tests).
add_library(fl_tools STATIC differential.cpp)
target_include_directories(fl_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fl_tools PUBLIC fl_conformance fmt::fmt)

add_executable(fixedlight fixedlight.cpp)
target_link_libraries(fixedlight PRIVATE fl_tools fl_conformance CLI11::CLI11 fmt::fmt)
add_dependencies(fixedlight fl-record)

# The README's examples of the three ways in (a scene, a program, a trace), run as written.
add_test(NAME "readme: the three ways in"
         COMMAND ${CMAKE_SOURCE_DIR}/tools/readme-examples.sh ${CMAKE_BINARY_DIR})
set_tests_properties("readme: the three ways in" PROPERTIES LABELS conformance TIMEOUT 600)

file(GLOB tools_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
fl_add_tests(tools_tests fl_tools ${tools_tests})


# Random differential testing as a gate: the seeds every class found so far has been fixed or
# named for (README "Random scenes"), on both drivers; any failure fails the test, with its
# reason. Seeds beyond it still show open classes; see the README's measured results.
add_test(NAME "random: seeds 1-200 compare clean on both drivers"
         COMMAND fixedlight random --seeds 1-200 --driver both --no-minimise)
set_tests_properties("random: seeds 1-200 compare clean on both drivers" PROPERTIES LABELS conformance TIMEOUT 900
                     COST 1000)  # the longest test: started first, beside the others
