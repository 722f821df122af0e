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
      --efficiency            per-period columns v_net, E_in, mu, E_pos, mu_pos (Ch. 7; a periodic --torque)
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
      --param, --init, --t-end T (200), --dt DT (0.1), --update U (0.01), --format csv|jsonl|table,
      --efficiency (the per-period columns of simulate --efficiency, for the plan's Omega),
      --plan improved|dissertation (path goals: ours, or the text's phase convention (4.7)),
      --outer-loop on|off (viscous speed and path goals: off is the text's open plan, Fig. 4.2)
  fit --A A --Omega W --harmonics u_c=..,A_u=..,B_u=..,A_w=..,B_w=.. [--wave sin|cos]
                              surrogate sleigh (m b, m, c, alpha) by non-negative least squares (3.13)
  export FILE.mcap [--id ID] [--format csv|jsonl|table]
                              the states of a sleigh-record recording: with --id the columns of simulate,
                              else id,server,seq,t,x,y,theta,tau,lambda,energy,mode,status

  poincare MODEL --section NAME=VALUE [options]   crossings of a state coordinate (Fig. 5.8, 5.11)
      --period P              the section NAME = VALUE (mod P), e.g. 2pi, pi/2; 0 = one value
      --direction up|down|both  crossings counted (default up)
      --transient T --t-end T   record crossings in [T, t-end] (default 0, transient + 1000)
      --max-points N          stop after N points
      --param, --init, --energy E (scale the velocities onto energy E), --engine, --rtol, --atol,
      --format csv|jsonl|table  rows n, t, return_time, direction, state, energy
  lyapunov MODEL [options]    Lyapunov spectrum by Benettin's method, JSON (Ch. 5, Fig. 5.9)
      --transient T (1e4) --duration T (4e4) --qr-interval DT (1) --record DT (duration/200)
      --coords a,b,..         subsystem (default: all states but x, y, theta)
      --count K --seed S      the K largest exponents; the random initial frame's seed (1)
      --param, --init, --energy E, --engine, --rtol, --atol
  psd --column NAME [options] Welch power spectral density of a CSV column (Fig. 5.12-5.13)
      --csv FILE|-            the CSV (default stdin), e.g. from 'simulate'; '#' lines skipped
      --t-column t --from T --to T   the time column and the range used
      --segment N (4096) --overlap O (0.5)   Hann segments; rows f, psd, then a '#' summary
  equilibria MODEL [options]  fixed points of the reduced dynamics (rest, lines, circles), KINSOL from
                              seeds, AutoDiff Jacobian, eigenvalues and stability; JSON (or --format csv)
      --seed k=v[,k=v]        one seed (repeatable; unnamed entries are 0)
      --grid NAME=A:B:N       a seed grid over a state entry (repeatable; crossed with every --seed)
      --energy E              on the energy level E (energy-conserving models; eigenvalues restricted to it)
      --tau T                 under the constant torque T
      --linearize             no Newton: the spectrum at each seed as given (with --energy, u from the
                              energy and the text's chart eliminating u; a diagnostic off fixed points)
      --param k=v, --engine, --format json|csv
  continue MODEL --vary P --from A --to B --seed k=v,.. [options]
                              an equilibrium followed in P (E, tau or a model parameter) by pseudo-arclength
                              (--natural: natural parameter); folds, Hopf points, branch points and
                              node-focus changes located by bisection to --locate-tol (1e-6) in P
      --energy E, --tau T, --param k=v, --step S (0.01), --max-step S, --max-points N (5000),
      --engine, --format json|csv
  sweep MODEL --axis NAME=A:B:N|V1,V2,.. [options]
                              a grid of independent forced simulations on every core; per point v_net,
                              E_in (input energy per period), mu (efficiency, Ch. 7), turn_rate; CSV
      NAME: A | Omega | tau0 | phi | settle | param.NAME | init.NAME (repeatable --axis)
      --torque periodic:..    the forcing the axes modify (default A=0, Omega=1, sin)
      --param, --init, --settle S (0), --settle-periods N (40), --measure-periods N (1)
      --mean NAMES --final NAMES  window means / final values of states
      --out FILE              rows as they finish, resumable (rerun the same command), sorted at the end
      --threads N (all cores), --progress S (2; 0 off), --rtol, --atol, --max-steps, --engine, --bdf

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
    if (command == "models")
      out = cli::ModelsCommand(args);
    else if (command == "simulate")
      out = analyze::SimulateCommand(args);
    else if (command == "hb")
      out = analyze::HbCommand(args);
    else if (command == "track")
      out = analyze::TrackCommand(args);
    else if (command == "fit")
      out = analyze::FitCommand(args);
    else if (command == "export")
      out = analyze::ExportCommand(args);
    else if (command == "poincare")
      out = analyze::PoincareCommand(args);
    else if (command == "lyapunov")
      out = analyze::LyapunovCommand(args);
    else if (command == "psd")
      out = analyze::PsdCommand(args);
    else if (command == "equilibria")
      out = analyze::EquilibriaCommand(args);
    else if (command == "continue")
      out = analyze::ContinueCommand(args);
    else if (command == "sweep")
      out = analyze::SweepCommand(args);
    else
      throw cli::UsageError("unknown command '" + command + "' (try --help)");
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
