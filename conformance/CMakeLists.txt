# fl_conformance: the OSMesa reference backend, the engine backend, the diffs, tolerances and
# reports. Public headers under include/fixedlight/conformance/.
file(GLOB conformance_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fl_conformance STATIC ${conformance_sources})
target_include_directories(fl_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fl_conformance PUBLIC fl_lighting fl_raster fl_scenes PRIVATE PkgConfig::OSMESA
                      nlohmann_json::nlohmann_json fmt::fmt)
# The reference always runs in a child process: this executable, found by absolute path.
target_compile_definitions(fl_conformance PRIVATE
  FL_REFERENCE_EXE="$<TARGET_FILE:fl-reference>")

add_executable(fl-reference reference_main.cpp)
target_link_libraries(fl-reference PRIVATE fl_conformance)

file(GLOB conformance_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
if(conformance_tests)
  fl_add_tests(conformance_tests fl_conformance ${conformance_tests})
  add_dependencies(conformance_tests fl-reference fl-record fixedlight)
  target_link_libraries(conformance_tests PRIVATE PkgConfig::OSMESA)  # the GL error table test's in-process Mesa
  target_compile_definitions(conformance_tests PRIVATE
    FL_FIXEDLIGHT_EXE="$<TARGET_FILE:fixedlight>"
    FL_CORPUS_DIR="${CMAKE_SOURCE_DIR}/scenes/corpus"
    FL_TEST_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/scenes"
    FL_STRESS_DIR="${CMAKE_SOURCE_DIR}/scenes/stress")
endif()

# The known reference defects, compiled in from their one data file.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/known_defects.json FL_KNOWN_DEFECTS_JSON)
configure_file(known_defects_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/known_defects_data.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/known_defects.json)
target_sources(fl_conformance PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/known_defects_data.cpp)
target_link_libraries(fl_conformance PRIVATE PNG::PNG OpenEXR::OpenEXR)

# Every corpus scene, C program and trace is a CTest test per driver (label conformance):
# `ctest -L conformance -j2`. A program is compiled and recorded, a trace imported, first.
file(GLOB fl_corpus_scenes CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenes/corpus/*.scn
     ${CMAKE_SOURCE_DIR}/scenes/corpus/*.c ${CMAKE_SOURCE_DIR}/scenes/corpus/*.trace)
foreach(scene ${fl_corpus_scenes})
  get_filename_component(scene_name ${scene} NAME)
  string(REGEX REPLACE "\\.scn$" "" scene_name "${scene_name}")
  foreach(driver llvmpipe softpipe)
    add_test(NAME "conformance: ${scene_name} (${driver})"
             COMMAND fixedlight compare ${scene} --driver ${driver})
    set_tests_properties("conformance: ${scene_name} (${driver})" PROPERTIES LABELS conformance TIMEOUT 300)
  endforeach()
endforeach()

# Every scene compiled as C against OSMesa, pixel for pixel against the reference and fixedlight render.
add_subdirectory(tests/compiled_c)

# ---- fuzzing (tools/fuzz.sh): the whole command path under libFuzzer, ASan and UBSan ----
if(FL_FUZZ)
  add_executable(fl_command_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/command_path_fuzz.cpp)
  target_link_libraries(fl_command_fuzz PRIVATE fl_conformance nlohmann_json::nlohmann_json)
  target_include_directories(fl_command_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/scenes/src)
  target_link_options(fl_command_fuzz PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fl_command_fuzz PRIVATE
    FL_FUZZ_RESULT_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/reference_result_scene.scn")
endif()
