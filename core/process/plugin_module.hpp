#pragma once
// Shared modules that a process loads only when a run needs them (libtorch, libsumo: each costs a
// process a few hundred libraries at start-up). A module lives beside the library that loads it
// and exports one extern "C" function that returns what it offers.

#include <string>

namespace occloop {

// Loads `file` from the folder of the shared library that holds `anchor` (the address of any
// function of that library) and returns the address of its symbol `entry`. `what` says what the
// module holds, for the errors: std::runtime_error naming the file and the loader's reason where
// the file cannot be loaded, or the symbol where the file lacks it. `global`: the module's symbols
// (and its libraries') resolve what is loaded after it (RTLD_GLOBAL). The module stays loaded.
void* loadModuleEntry(const void* anchor, const std::string& file, const char* entry, const std::string& what,
                      bool global = false);

}  // namespace occloop
