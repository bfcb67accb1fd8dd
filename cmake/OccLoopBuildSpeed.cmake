# What makes the build faster without changing what it builds: unity builds, lld as the linker
# where it is installed, ccache where it is installed.

option(OCCLOOP_UNITY "Unity builds: each target compiles its sources in batches" ON)
set(OCCLOOP_UNITY_BATCH_SIZE 8 CACHE STRING "Sources per unity batch")
option(OCCLOOP_LLD "Link with lld where the compiler accepts -fuse-ld=lld" ON)
option(OCCLOOP_CCACHE "Compile through ccache where it is installed" ON)

if(OCCLOOP_UNITY AND NOT OCCLOOP_SANITIZE_CORE)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${OCCLOOP_UNITY_BATCH_SIZE})
endif()

if(OCCLOOP_LLD AND NOT OCCLOOP_SANITIZE_CORE)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld OCCLOOP_HAVE_LLD)
  if(OCCLOOP_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

if(OCCLOOP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(OCCLOOP_CCACHE_PROGRAM ccache)
  if(OCCLOOP_CCACHE_PROGRAM)
    # ccache and precompiled headers: its pch_defines and time_macros sloppiness, and GCC's
    # -fpch-preprocess for a PCH given with -include (as CMake gives it).
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        "CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime"
        ${OCCLOOP_CCACHE_PROGRAM})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      add_compile_options(-fpch-preprocess)
    endif()
    message(STATUS "occloop: compiling through ${OCCLOOP_CCACHE_PROGRAM}")
  endif()
endif()
