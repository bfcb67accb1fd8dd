occloop_version: 0.1.0
git_commit: 43c8d9b473d7513d209f84a261acb3ac1315c881
git_dirty: true
build_type: Release
compiler: GNU 12.2.0
sumo_version: 1.15.0
libtorch_version: 1.13.0
command: train-occ
