# sleigh::models — pure computation: dynamics, integration, control, analysis.
# Depends on Eigen and SUNDIALS only: no DDS, no JSON, no logging, no clocks, no threads.
add_library(sleigh_models
  src/catalogue.cc
  src/chaplygin.cc
  src/viscous.cc
  src/passive_rotor.cc
  src/elastic_rotor.cc
  src/two_link.cc
  src/one_link.cc
  src/compliant.cc
  src/kresling.cc
  src/integrator.cc
  src/controller.cc
  src/newton.cc
  src/harmonic_balance.cc
  src/path.cc
  src/period_meter.cc
  src/speed_heading.cc
  src/path_follower.cc
  src/closed_loop.cc
  src/well_switch.cc
  src/shooting.cc
  src/surrogate_fit.cc
  src/goal_grammar.cc
  src/analysis/poincare.cc
  src/analysis/lyapunov.cc
  src/analysis/psd.cc
  src/analysis/energy_scaling.cc
  src/analysis/linearization.cc
  src/analysis/equilibrium.cc
  src/analysis/continuation.cc
  src/analysis/forced_response.cc
  src/analysis/limit_cycle_error.cc
  src/analysis/sweep.cc
)
add_library(sleigh::models ALIAS sleigh_models)
target_include_directories(sleigh_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sleigh_models
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
          SUNDIALS::sunnonlinsolfixedpoint SUNDIALS::kinsol sleigh::warnings)
