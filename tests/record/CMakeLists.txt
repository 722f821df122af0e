# Recordings (client/record/): the MCAP writer and reader and the CDR decoding as unit tests; the
# programs end to end against a real sleighd, their files read by the official MCAP TypeScript
# reader and Foxglove's CDR decoder under node (npm packages pinned in package-lock.json here,
# installed into the build directory by setup_node.sh, the fixture of the tests that need them).
sleigh_add_test(record_test
  SOURCES mcap_test.cc cdr_test.cc
  LIBS sleigh::mcap sleigh::recording sleigh::wire
  LABELS unit)
target_include_directories(record_test PRIVATE ${PROJECT_SOURCE_DIR}/client/record)  # crc32.h, bytes.h

find_program(SLEIGH_NODE node REQUIRED)
set(node_dir ${CMAKE_BINARY_DIR}/record-node)
add_test(NAME record.node_setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup_node.sh ${node_dir})
set_tests_properties(record.node_setup PROPERTIES FIXTURES_SETUP record_node LABELS record TIMEOUT 600)

add_executable(record_e2e_test record_e2e_test.cc ../e2e/process.cc ../e2e/e2e_support.cc ../support/dds_test_main.cc)
target_include_directories(record_e2e_test PRIVATE ../support ../e2e ${PROJECT_SOURCE_DIR}/client/record)  # cdr.h
target_link_libraries(record_e2e_test PRIVATE sleigh::client sleigh::recording sleigh::wire nlohmann_json::nlohmann_json
                      GTest::gtest sleigh::warnings)
target_compile_definitions(record_e2e_test PRIVATE SLEIGH_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           SLEIGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLEIGH_NODE="${SLEIGH_NODE}"
                           SLEIGH_NODE_MODULES="${node_dir}/node_modules")
set_target_properties(record_e2e_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(record_e2e_test sleighd sleighctl sleigh-analyze sleigh-record sleigh-replay)
foreach(suite_timeout RoundTrip:120 Crash:90)
  string(REPLACE ":" ";" parts ${suite_timeout})
  list(GET parts 0 suite)
  list(GET parts 1 seconds)
  sleigh_take_domain(domain)
  add_test(NAME record.${suite} COMMAND record_e2e_test --gtest_filter=${suite}.*)
  set_tests_properties(record.${suite} PROPERTIES LABELS "record;e2e" TIMEOUT ${seconds} FIXTURES_REQUIRED record_node
                       ENVIRONMENT "SLEIGH_TEST_DOMAIN=${domain}")
endforeach()

add_test(NAME record.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_cli_test.sh $<TARGET_FILE:sleigh-record>
         $<TARGET_FILE:sleigh-replay> $<TARGET_FILE:sleigh-analyze>)
set_tests_properties(record.cli PROPERTIES LABELS "record;cli" TIMEOUT 60)
