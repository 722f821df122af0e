// The goal grammar shared by `sleigh-analyze track` and `sleighctl goal`:
//   none
//   periodic:A=2,Omega=1[,tau0=0][,phi=0][,phase=sin|cos]
//   speed:v=0.2[,heading=1.57][,Omega=1][,law=proportional|integral][,K=-1]
//   path:line:X0,Y0,DIR[,v=0.2][,L=2][,Omega=1][,K=-1]
//   path:circle:CX,CY,R[,v=0.2][,L=1.5][,Omega=1][,K=-1][,cw=1]
//   path:waypoints:X1,Y1;X2,Y2;...[,v=0.2][,L=2][,Omega=1][,K=-1][,end=stop|hold]
//   well:to=0|1[,Kp=..][,Kd=..][,e=0.01][,e_rate=..][,A=100][,Omega=1][,tau0=0][,phase=sin|cos]
// Positional numbers are coordinates; name=value tokens are options, anywhere after the kind.
#pragma once

#include <string>

#include "args.h"
#include "sleigh/control/goal.h"

namespace sleigh::cli {

// Throws UsageError naming the bad token, prefixed with `option` (the command-line option or
// config field the text came from); the result also passes control::Validate.
control::Goal ParseGoal(const std::string& text, const std::string& option = "--goal");

}  // namespace sleigh::cli
