occloop_version: 0.1.0
git_commit: d7495308deb7dd8940e51847117dc37193f3e7e5
git_dirty: true
build_type: Release
compiler: GNU 12.2.0
sumo_version: 1.15.0
libtorch_version: 1.13.0
command: train-occ
