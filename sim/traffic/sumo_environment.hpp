#pragma once
// Where SUMO lives on this machine, and the environment its tools need.
//
// SUMO's tools reject generated route files unless SUMO_HOME is set (they try to fetch the XML
// schema otherwise), and only login shells get it from /etc/profile.d: the project sets it itself.

#include <filesystem>
#include <string>

namespace occloop {

// Sets SUMO_HOME to /usr/share/sumo when it is unset; throws std::runtime_error naming the path
// when no SUMO installation is found there. Returns the SUMO_HOME in effect.
std::filesystem::path ensureSumoHome();

// A SUMO program (netgenerate, netconvert, duarouter, sumo) from PATH or /usr/bin.
std::filesystem::path sumoBinary(const std::string& name);
// A Python tool under $SUMO_HOME/tools (e.g. "randomTrips.py").
std::filesystem::path sumoTool(const std::string& name);

// The version libsumo reports, e.g. "SUMO 1.15.0" (needs no running simulation).
std::string libsumoVersion();

}  // namespace occloop
