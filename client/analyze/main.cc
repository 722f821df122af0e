// sleigh-analyze: offline analysis of the sleigh models (no DDS). See --help.
#include <cstdio>
#include <exception>
#include <string>

#include "commands.h"
#include "sleigh/cli/args.h"
#include "sleigh/cli/models_command.h"
#include "sleigh/control/goal_grammar.h"
#include "sleigh/models/params.h"

namespace {

const char* kUsage = R"(usage: sleigh-analyze COMMAND [options]

commands:
  models                      the model catalogue as JSON: ids, parameters (defaults, units), states
  simulate MODEL [options]    integrate one model and print its trajectory
      --param k=v[,k=v]       model parameter (repeatable; names from 'models')
      --init k=v[,k=v]        initial state entry (x, y, theta, shape, velocities)
      --torque SPEC           periodic:A=2,Omega=1[,tau0=0][,phi=0][,phase=sin|cos] | constant:tau=V | none
      --t-end T               end time [s] (default 100)
      --dt DT                 output interval [s] (default 0.1)
      --rtol R --atol A       CVODE tolerances (default 1e-8, 1e-10)
      --max-steps N           CVODE steps allowed per output interval (default 100000)
      --engine                evaluate with the generic engine instead of the closed form
      --bdf                   BDF instead of Adams
      --format csv|jsonl|table  (default csv)

  hb MODEL [options]          harmonic balance (viscous) or shooting (other forced models), JSON
      --A A [--Omega W]       forward: the limit cycle of tau = A sin(Omega t), (3.6)
      --speed V [--Omega W]   inverse: the amplitude for average speed V, (3.6) + (3.10)
      --path line|circle --speed V [--R R] [--K -1] [--phase aligned|dissertation]
                              Chapter 4's 11 equations (tau0, A) for tau = tau0 + A cos + K sin(theta - theta_r)
      --param k=v             model parameters
  track MODEL --goal GOAL [options]   closed loop under a controller; trajectory + per-period
                              v_bar, theta_bar, e_v, heading_error, cross_track; last line: summary JSON
      GOAL: none | periodic:A=2,Omega=1 | speed:v=0.2[,heading=1.57][,law=integral]
            | path:line:X0,Y0,DIR[,v=0.2,L=2] | path:circle:CX,CY,R[,v=0.2,L=1.5]
            | path:waypoints:X1,Y1;X2,Y2;...[,end=stop|hold] | well:to=0|1[,Kp,Kd,e,e_rate,A=100,Omega]
      --param, --init, --t-end T (200), --dt DT (0.1), --update U (0.01), --format csv|jsonl|table
  fit --A A --Omega W --harmonics u_c=..,A_u=..,B_u=..,A_w=..,B_w=.. [--wave sin|cos]
                              surrogate sleigh (m b, m, c, alpha) by non-negative least squares (3.13)
  export FILE.mcap [--id ID] [--format csv|jsonl|table]
                              the states of a sleigh-record recording: with --id the columns of simulate,
                              else id,server,seq,t,x,y,theta,tau,lambda,energy,mode,status

exit status: 0 success, 2 bad arguments, 1 computation failed; errors are one line on stderr.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace sleigh;
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  cli::ArgScanner args(argc, argv, 2);
  try {
    std::string out;
    if (command == "models") out = cli::ModelsCommand(args);
    else if (command == "simulate") out = analyze::SimulateCommand(args);
    else if (command == "hb") out = analyze::HbCommand(args);
    else if (command == "track") out = analyze::TrackCommand(args);
    else if (command == "fit") out = analyze::FitCommand(args);
    else if (command == "export") out = analyze::ExportCommand(args);
    else throw cli::UsageError("unknown command '" + command + "' (try --help)");
    std::fwrite(out.data(), 1, out.size(), stdout);
    return 0;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "sleigh-analyze: error: %s\n", e.what());
    return 2;
  } catch (const control::GoalSyntaxError& e) {  // a goal or torque that does not parse
    std::fprintf(stderr, "sleigh-analyze: error: %s\n", e.what());
    return 2;
  } catch (const models::ParameterError& e) {
    std::fprintf(stderr, "sleigh-analyze: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sleigh-analyze: error: %s\n", e.what());
    return 1;
  }
}
