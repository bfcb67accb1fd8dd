occloop_version: 0.1.0
git_commit: 6a45f3805d9eb2de81512a2df68a2e33a4649c07
git_dirty: true
build_type: Release
compiler: GNU 12.2.0
sumo_version: 1.15.0
libtorch_version: 1.13.0
command: train-occ
