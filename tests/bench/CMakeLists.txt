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

# The fleet benchmark: N viscous instances at 100 Hz, all states to one subscriber process
# (real sleighd, real DDS on loopback), with ddsperf as the transport baseline.
add_executable(sleigh-fleet-bench fleet_bench.cc ../e2e/process.cc)
target_include_directories(sleigh-fleet-bench PRIVATE ../e2e)
target_link_libraries(sleigh-fleet-bench PRIVATE sleigh::client nlohmann_json::nlohmann_json sleigh::warnings)
target_compile_definitions(sleigh-fleet-bench PRIVATE SLEIGH_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set_target_properties(sleigh-fleet-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(sleigh-fleet-bench sleighd)
