occloop_version: 0.1.0
git_commit: b4bdf335ae1c90be3c5148b67b5669af81ff5e61
git_dirty: true
build_type: Release
compiler: GNU 12.2.0
sumo_version: 1.15.0
libtorch_version: 1.13.0
command: train-occ
