# Benchmarks print JSON; they are built with the project and run by tests/bench/run.sh and
# tests/bench/run_fleet.sh, never by ctest (speed is measured as ratios against a
# baseline run side by side, not as a test).
add_executable(bench_integration bench_integration.cc)
target_link_libraries(bench_integration PRIVATE sleigh::models nlohmann_json::nlohmann_json
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint sleigh::warnings)
add_executable(bench_harmonic_balance bench_harmonic_balance.cc)
target_link_libraries(bench_harmonic_balance PRIVATE sleigh::models nlohmann_json::nlohmann_json sleigh::warnings)
set_target_properties(bench_integration bench_harmonic_balance PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# The DDS benchmarks: a real sleighd and real DDS on loopback, ddsperf as the transport
# baseline in the same run. Fleet: N viscous instances at 100 Hz, all states to one subscriber
# process. Latency: torque write to the first state that carries it. Memory: RSS per instance
# and its growth over a long run.
add_library(sleigh_bench_dds STATIC dds_bench.cc ../e2e/process.cc)
target_include_directories(sleigh_bench_dds PUBLIC ../e2e)
target_link_libraries(sleigh_bench_dds PUBLIC nlohmann_json::nlohmann_json PRIVATE sleigh::warnings)
target_compile_definitions(sleigh_bench_dds PRIVATE SLEIGH_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
foreach(b fleet latency memory lockstep)
  add_executable(sleigh-${b}-bench ${b}_bench.cc)
  target_link_libraries(sleigh-${b}-bench PRIVATE sleigh_bench_dds sleigh::client sleigh::warnings)
  set_target_properties(sleigh-${b}-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(sleigh-${b}-bench sleighd sleigh-speed-controller)
endforeach()

# sleigh-web's streaming channel: server-sent events (cpp-httplib) against WebSocket
# (websocketpp on standalone asio, both Debian packages), the same frames to headless Chromium
# (run_web_channel.sh). Built only where websocketpp is installed (docker/debian-packages.txt).
find_path(WEBSOCKETPP_INCLUDE websocketpp/server.hpp)
find_path(ASIO_INCLUDE asio.hpp)
if(WEBSOCKETPP_INCLUDE AND ASIO_INCLUDE)
  add_executable(sleigh-web-channel-bench web_channel_bench.cc)
  target_link_libraries(sleigh-web-channel-bench PRIVATE sleigh_web_core PkgConfig::HTTPLIB Threads::Threads
                        sleigh::warnings)
  set_target_properties(sleigh-web-channel-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
# The recorder: a real sleighd and a real sleigh-record, states per second written with no loss
# beside the fleet's rate (tests/bench/run_record.sh).
add_executable(sleigh-record-bench record_bench.cc)
target_link_libraries(sleigh-record-bench PRIVATE sleigh_bench_dds sleigh::client sleigh::recording sleigh::warnings)
set_target_properties(sleigh-record-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(sleigh-record-bench sleighd sleigh-record)
# Crash recovery's costs: capture, encode, atomic write, load and restore of a checkpoint.
add_executable(sleigh-checkpoint-bench checkpoint_bench.cc)
target_link_libraries(sleigh-checkpoint-bench PRIVATE sleigh_server_state sleigh_server_json
  nlohmann_json::nlohmann_json sleigh::warnings)
set_target_properties(sleigh-checkpoint-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
