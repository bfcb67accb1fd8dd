#!/usr/bin/env bash
# The main job of README.md: installs what is missing, builds, and runs `occloop info` (and a
# render of the first key frame) on a nuScenes-layout dataroot.
#   scripts/main.sh DATAROOT [VERSION]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/scripts/env.sh"
if [[ $# -lt 1 ]]; then
  echo "usage: scripts/main.sh DATAROOT [VERSION]   (a nuScenes-layout folder, e.g. /data/nuscenes v1.0-mini)" >&2
  exit 2
fi
dataroot="$1"
version="${2:-v1.0-mini}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
occloop="${BUILD_DIR:-$root/build}/bin/occloop"
"$occloop" info "$dataroot" --version "$version"
"$occloop" render "$dataroot" --version "$version" --out "$root/results/render"
