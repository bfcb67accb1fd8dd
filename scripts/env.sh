# Sourced by the project's scripts: the environment SUMO's tools need (only login shells get it).
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
