# All dependencies come from Debian packages (see README "Set-up"). Every one of them is looked
# up here, so a missing package fails at configure time, but each is linked only by the library
# that uses it (torch in perception/occnet and planning/gru alone).

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(PNG REQUIRED)
find_package(libjpeg-turbo REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# libzip through pkg-config: Debian's libzip CMake config also imports the zipcmp/zipmerge/ziptool
# programs, which live in other packages, and fails without them.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(TBB REQUIRED)
find_package(pugixml REQUIRED)

if(OCCLOOP_SANITIZE_CORE)  # the sanitizer and fuzzing tree builds the core library alone
  if(OCCLOOP_BUILD_TESTS)
    find_package(GTest REQUIRED)
  endif()
  return()
endif()

# Planning.
find_package(ompl REQUIRED)  # lower case: Debian's config is ompl-config.cmake
if(NOT TARGET occloop::ompl)
  add_library(occloop_ompl INTERFACE)
  target_include_directories(occloop_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(occloop_ompl INTERFACE ${OMPL_LIBRARIES})
  add_library(occloop::ompl ALIAS occloop_ompl)
endif()
find_package(Ceres REQUIRED)
find_package(fcl REQUIRED)

# Simulation. SUMOConfig.cmake carries no version file: do not ask for a version.
find_package(SUMO REQUIRED)

# Learned parts. Debian's libtorch is CPU-only; pass -DTorch_DIR=<libtorch>/share/cmake/Torch to
# build against a CUDA libtorch instead.
find_package(Torch REQUIRED)
message(STATUS "occloop: libtorch ${Torch_VERSION} from ${Torch_DIR}")

# Python: the module (python/) and the interpreter the binary embeds for planners written in
# Python. Debian's /usr/bin/python3, not a pyenv python3 first on PATH, which lacks numpy.
set(PYBIND11_FINDPYTHON ON)
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module Development.Embed REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
# The executables that embed the interpreter link libpython even where their own objects call
# none of it (the `python` planner's library does, and links no libpython: python/CMakeLists.txt):
# without --no-as-needed, Debian's default --as-needed drops it.
set(OCCLOOP_EMBED_PYTHON pybind11::embed -Wl,--push-state,--no-as-needed ${Python_LIBRARIES} -Wl,--pop-state)

if(OCCLOOP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(OCCLOOP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
