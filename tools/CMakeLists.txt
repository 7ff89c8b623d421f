add_executable(fixedlight fixedlight.cpp)
target_link_libraries(fixedlight PRIVATE fl_conformance CLI11::CLI11 fmt::fmt)
add_dependencies(fixedlight fl-record)
