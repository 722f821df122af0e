# Benchmarks print JSON; they are built with the project and run by tests/bench/run.sh, never
# by ctest (speed is measured as ratios against a baseline run side by side, not as a test).
add_executable(bench_integration bench_integration.cc)
target_link_libraries(bench_integration PRIVATE sleigh::models nlohmann_json::nlohmann_json
  SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint sleigh::warnings)
add_executable(bench_harmonic_balance bench_harmonic_balance.cc)
target_link_libraries(bench_harmonic_balance PRIVATE sleigh::models nlohmann_json::nlohmann_json sleigh::warnings)
set_target_properties(bench_integration bench_harmonic_balance PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
