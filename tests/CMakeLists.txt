# Tests: unit/ (server core, helpers), models/ (physics against the dissertation),
# cli/ (the programs as a user runs them), bench/ (benchmarks: built, not run by ctest).
include(GoogleTest)

# sleigh_add_test(NAME SOURCES... [LIBS ...] [LABELS ...])
function(sleigh_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main sleigh::warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

sleigh_add_test(models_test
  SOURCES
    models/chaplygin_test.cc
    models/viscous_test.cc
    models/passive_rotor_test.cc
    models/elastic_rotor_test.cc
    models/two_link_test.cc
    models/one_link_test.cc
    models/compliant_test.cc
    models/kresling_test.cc
    models/engine_vs_closed_form_test.cc
    models/validation_test.cc
    unit/integrator_test.cc
  LIBS sleigh::models
  LABELS models)

sleigh_add_test(control_test
  SOURCES
    control/harmonic_balance_test.cc
    control/path_following_test.cc
    control/speed_heading_test.cc
    control/surrogate_fit_test.cc
    control/shooting_test.cc
    control/well_switch_test.cc
  LIBS sleigh::models
  LABELS control)

sleigh_add_test(cli_unit_test
  SOURCES unit/goal_grammar_test.cc
  LIBS sleigh::cli
  LABELS unit)

# The CLI as a user runs it (exit codes, one-line errors, nothing printed half).
add_test(NAME cli.analyze COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze_cli_test.sh
         $<TARGET_FILE:sleigh-analyze>)
set_tests_properties(cli.analyze PROPERTIES LABELS cli)

add_subdirectory(bench)
