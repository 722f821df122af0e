# Tests: unit/ (helpers), models/ (physics against the dissertation), server/ (the server core
# against an in-process fake transport), wire/ (the IDL and QoS on real DDS), e2e/ (several
# processes on real DDS over loopback), cli/ (the programs as a user runs them), bench/
# (benchmarks: built, not run by ctest).
include(GoogleTest)

# Every DDS test gets its own DDS domain (ctest -j runs them in parallel; at most
# MaxAutoParticipantIndex processes per domain), counting up from 100; 0 is the demo's. Two
# checkouts testing at once on one machine must not share domains: give the second another base,
# e.g. SLEIGH_TEST_DOMAIN_BASE=150 bash tests/run.sh (Cyclone allows domain ids up to 232).
if(DEFINED ENV{SLEIGH_TEST_DOMAIN_BASE})
  set(SLEIGH_NEXT_TEST_DOMAIN $ENV{SLEIGH_TEST_DOMAIN_BASE} CACHE INTERNAL "")
else()
  set(SLEIGH_NEXT_TEST_DOMAIN 100 CACHE INTERNAL "")
endif()
function(sleigh_take_domain out)
  set(${out} ${SLEIGH_NEXT_TEST_DOMAIN} PARENT_SCOPE)
  math(EXPR next "${SLEIGH_NEXT_TEST_DOMAIN} + 1")
  set(SLEIGH_NEXT_TEST_DOMAIN ${next} CACHE INTERNAL "")
endfunction()

# A gtest binary that uses DDS: one ctest test (one process, one domain), run with a main that
# refuses to start without CYCLONEDDS_URI.
function(sleigh_add_dds_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} support/dds_test_main.cc)
  target_include_directories(${name} PRIVATE support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest sleigh::warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  sleigh_take_domain(domain)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "SLEIGH_TEST_DOMAIN=${domain}")
endfunction()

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
    models/planar_body_test.cc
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
    control/goal_grammar_test.cc
    control/restart_test.cc
    control/control_facts_test.cc
  LIBS sleigh::models
  LABELS control)

# The analyses against cases with known answers (equilibria, continuation, efficiency, sweeps).
sleigh_add_test(analysis_test
  SOURCES
    analysis/jacobian_test.cc
    analysis/equilibrium_test.cc
    analysis/continuation_test.cc
    analysis/forced_response_test.cc
    analysis/limit_cycle_error_test.cc
  LIBS sleigh::models
  LABELS analysis)

# The Ch. 5 analyses (Poincare maps, Lyapunov spectra, Welch PSD) and the closed-form Jacobian
# they use, each against a case with a known answer.
sleigh_add_test(analysis_chaos_test
  SOURCES
    analysis/closed_form_jacobian_test.cc
    analysis/poincare_test.cc
    analysis/lyapunov_test.cc
    analysis/psd_test.cc
  LIBS sleigh::models
  LABELS analysis)

# The CLI as a user runs it (exit codes, one-line errors, nothing printed half).
add_test(NAME cli.analyze COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze_cli_test.sh
         $<TARGET_FILE:sleigh-analyze>)
set_tests_properties(cli.analyze PROPERTIES LABELS cli)
add_test(NAME cli.analyze_sweep_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze_sweep_resume_test.sh
         $<TARGET_FILE:sleigh-analyze>)
set_tests_properties(cli.analyze_sweep_resume PROPERTIES LABELS "cli;analysis" TIMEOUT 180)
add_test(NAME cli.sleighctl COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sleighctl_cli_test.sh
         $<TARGET_FILE:sleighctl> $<TARGET_FILE:sleigh-analyze>)
set_tests_properties(cli.sleighctl PROPERTIES LABELS cli TIMEOUT 60)
add_test(NAME cli.sleighd COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sleighd_cli_test.sh $<TARGET_FILE:sleighd>)
set_tests_properties(cli.sleighd PROPERTIES LABELS cli TIMEOUT 60)

sleigh_add_test(server_core_test
  SOURCES server/world_test.cc server/world_servers_test.cc server/scheduler_test.cc server/server_loop_test.cc
          server/config_json_test.cc server/barrier_test.cc server/lockstep_test.cc
          server/foreign_ids_test.cc server/plan_queue_test.cc server/checkpoint_test.cc
          server/log_limiter_test.cc server/request_keys_test.cc
  LIBS sleigh::server_core sleigh_server_json sleigh_server_state
  LABELS server)
target_include_directories(server_core_test PRIVATE server)

sleigh_add_test(ctl_output_test
  SOURCES client/ctl_output_test.cc
  LIBS sleigh_ctl_output nlohmann_json::nlohmann_json
  LABELS unit)

# sleigh-web's pure parts: the decimator, the JSON the browser reads, the commands' parsing.
sleigh_add_test(web_test
  SOURCES web/decimator_test.cc web/web_json_test.cc web/commands_test.cc
  LIBS sleigh_web_core sleigh::json nlohmann_json::nlohmann_json
  LABELS unit)

# The DDS adapter's translation, on plain samples (no DDS entities, no domain).
sleigh_add_test(translate_test
  SOURCES server/translate_test.cc
  LIBS sleigh_server_dds
  LABELS unit)

# Which instances lose their torque writer, on plain handles (no DDS).
sleigh_add_test(torque_writers_test
  SOURCES server/torque_writers_test.cc
  LIBS sleigh_server_dds
  LABELS unit)

# Short samples of every topic type through Cyclone's deserializer (the fuzz harness's reader).
add_library(sleigh_test_cdr STATIC fuzz/cdr_sample.cc)
target_include_directories(sleigh_test_cdr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_link_libraries(sleigh_test_cdr PUBLIC sleigh::idl CycloneDDS::ddsc)
sleigh_add_test(short_samples_test
  SOURCES wire/short_samples_test.cc
  LIBS sleigh_test_cdr
  LABELS dds)

sleigh_add_test(goal_wire_test
  SOURCES wire/goal_wire_test.cc wire/translate_test.cc
  LIBS sleigh::wire
  LABELS unit)

sleigh_add_dds_test(wire_test
  SOURCES wire/wire_test.cc
  LIBS sleigh::idl sleigh::wire
  LABELS dds)
target_compile_definitions(wire_test PRIVATE SLEIGH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

sleigh_add_dds_test(dds_inputs_test
  SOURCES server/dds_inputs_test.cc
  LIBS sleigh_server_dds sleigh::wire
  LABELS dds)

sleigh_add_dds_test(dds_transport_test
  SOURCES server/dds_transport_test.cc
  LIBS sleigh_server_dds sleigh::wire
  LABELS dds)

sleigh_add_dds_test(client_test
  SOURCES client/client_test.cc
  LIBS sleigh::client sleigh_server_dds
  LABELS dds)

# The client library's rules of several servers (placement, routing), pure: no DDS. The routing
# header is private to the library.
sleigh_add_test(client_rules_test
  SOURCES client/placement_test.cc client/routing_test.cc
  LIBS sleigh::client
  LABELS unit)
target_include_directories(client_rules_test PRIVATE ${PROJECT_SOURCE_DIR}/client/lib)

# End to end: sleighd, sleighctl and the example controller as separate processes on real DDS
# over loopback. One binary, one ctest test (and DDS domain) per suite, each bounded in time.
add_executable(e2e_test
  e2e/process.cc e2e/e2e_support.cc e2e/fleet_test.cc e2e/commands_test.cc e2e/goals_test.cc
  e2e/failsafe_test.cc e2e/harness_test.cc e2e/lockstep_test.cc e2e/multi_server_test.cc e2e/crash_recovery_test.cc
  e2e/old_idl_test.cc support/dds_test_main.cc)
target_include_directories(e2e_test PRIVATE support e2e)
target_link_libraries(e2e_test PRIVATE sleigh::client nlohmann_json::nlohmann_json GTest::gtest sleigh::warnings)
target_compile_definitions(e2e_test PRIVATE SLEIGH_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set_target_properties(e2e_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(e2e_test sleighd sleighctl sleigh-speed-controller sleigh-test-old-request-writer)
# A client built from an older IDL (e2e.OldIdl): C, its own generated type of the same name, so
# a program of its own.
idlc_generate(TARGET sleigh_old_request_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/e2e/old_idl/old_request.idl)
add_executable(sleigh-test-old-request-writer e2e/old_idl/old_request_writer.c)
target_link_libraries(sleigh-test-old-request-writer PRIVATE sleigh_old_request_idl CycloneDDS::ddsc)
target_include_directories(sleigh-test-old-request-writer PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(sleigh-test-old-request-writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# MultiServer (13 s when all goes well): the sum of its own limits, every wait at its worst
# (3 server starts of 10 s per test, 5 s per client request, 20 s per sleighctl run, the lease
# and rate windows), is about 400 s.
# CrashRecovery: two kill -9 cycles of at most 4 s of churn, 10 s of restart and 10 s of recovery each.
foreach(suite_timeout Fleet:60 Commands:60 Goals:210 FailSafe:60 Harness:30 MultiServer:420 Lockstep:150
        CrashRecovery:120 OldIdl:60 ServerNames:60)
  string(REPLACE ":" ";" parts ${suite_timeout})
  list(GET parts 0 suite)
  list(GET parts 1 seconds)
  sleigh_take_domain(domain)
  add_test(NAME e2e.${suite} COMMAND e2e_test --gtest_filter=${suite}.*)
  set_tests_properties(e2e.${suite} PROPERTIES LABELS e2e TIMEOUT ${seconds}
                       ENVIRONMENT "SLEIGH_TEST_DOMAIN=${domain}")
endforeach()

# sleigh-web in a real browser: a real sleighd (its default fleet) and sleigh-web on loopback,
# Debian's headless chromium driven by playwright-core (npm, pinned in web/package-lock.json;
# docker/setup.sh installs chromium and nodejs, tests/web/setup.sh playwright-core). The
# screenshot lands in build/tests/web/ (the README's is a copy of it).
find_program(NODE node)
sleigh_take_domain(domain)
add_test(NAME web.browser COMMAND ${NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.mjs)
set_tests_properties(web.browser PROPERTIES LABELS web TIMEOUT 240
  ENVIRONMENT "SLEIGH_TEST_DOMAIN=${domain};SLEIGH_SLEIGHD=$<TARGET_FILE:sleighd>;SLEIGH_WEB=$<TARGET_FILE:sleigh-web>;SLEIGH_ARTIFACTS=${CMAKE_BINARY_DIR}/tests/web")

add_subdirectory(record)
# DDS Security: a secured sleighd and sleighctl identities of every role, made by the setup tool
# (security/README.md). Handshakes take a few hundred ms each; about 60 s when all goes well.
sleigh_take_domain(domain)
# sleigh-test-forge writes forged catalogue entries as identities that must not be heard.
add_executable(sleigh-test-forge e2e/forge/forge_main.cc)
target_link_libraries(sleigh-test-forge PRIVATE sleigh::wire sleigh::warnings)
set_target_properties(sleigh-test-forge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_test(NAME e2e.Security COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/security_test.sh $<TARGET_FILE:sleighd>
         $<TARGET_FILE:sleighctl> ${PROJECT_SOURCE_DIR}/security/sleigh-security.sh
         $<TARGET_FILE:sleigh-test-forge>)
set_tests_properties(e2e.Security PROPERTIES LABELS e2e TIMEOUT 300 ENVIRONMENT "SLEIGH_TEST_DOMAIN=${domain}")
# The payload encrypted: a tcpdump capture on lo with security on holds no state value in clear,
# with security off (the control case) it does. Needs root (tcpdump).
sleigh_take_domain(domain)
add_test(NAME e2e.Capture COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/e2e/capture_test.sh $<TARGET_FILE:sleighd>
         $<TARGET_FILE:sleighctl> ${PROJECT_SOURCE_DIR}/security/sleigh-security.sh)
set_tests_properties(e2e.Capture PROPERTIES LABELS e2e TIMEOUT 180 ENVIRONMENT "SLEIGH_TEST_DOMAIN=${domain}")

add_subdirectory(bench)
