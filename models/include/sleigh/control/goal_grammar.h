// The text form of goals and periodic torques, shared by `sleigh-analyze track`, `sleighctl goal`
// and sleighd's configuration (pure: no I/O). The kinds and their keywords are control::kGoalKinds.
//   none
//   periodic:A=2,Omega=1[,tau0=0][,phi=0][,phase=sin|cos]
//   speed:v=0.2[,heading=1.57][,Omega=1][,law=proportional|integral][,K=-1]
//   path:line:X0,Y0,DIR[,v=0.2][,L=2][,Omega=1][,K=-1]
//   path:circle:CX,CY,R[,v=0.2][,L=1.5][,Omega=1][,K=-1][,cw=1]
//   path:waypoints:X1,Y1;X2,Y2;...[,v=0.2][,L=2][,Omega=1][,K=-1][,end=stop|hold]
//   well:to=0|1[,Kp=..][,Kd=..][,e=0.01][,e_rate=..][,A=100][,Omega=1][,tau0=0][,phase=sin|cos]
// Positional numbers are coordinates; name=value tokens are options, anywhere after the kind.
// Torques (sleigh-analyze simulate --torque): periodic:... as above | constant:tau=0.5 | none.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sleigh/control/goal.h"
#include "sleigh/control/periodic.h"

namespace sleigh::control {

// Text that does not parse, or parses to a goal control::Validate refuses. what() is one line
// that begins with the option or field the text came from ("--goal speed: needs v=SPEED").
class GoalSyntaxError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// `option` prefixes every message (the command-line option or config field, e.g. "--goal",
// "fleet[1].goal"); the result also passes control::Validate.
Goal ParseGoal(const std::string& text, const std::string& option = "--goal");
PeriodicTorque ParseTorque(const std::string& text, const std::string& option = "--torque");

// The grammar's lexical pieces, for other parsers of the same kind of text (the CLI's k=v lists):
// a finite number (`what` names it in the message), and `text` split at every `separator`.
double ParseNumber(const std::string& what, const std::string& text);
std::vector<std::string> Split(const std::string& text, char separator);

}  // namespace sleigh::control
