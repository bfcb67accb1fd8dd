#include "core/process/plugin_module.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

namespace occloop {

void* loadModuleEntry(const void* anchor, const std::string& file, const char* entry, const std::string& what,
                      bool global) {
  Dl_info info{};
  if (dladdr(anchor, &info) == 0 || info.dli_fname == nullptr) {
    throw std::runtime_error("cannot find the folder to load " + file + " (" + what + ") from");
  }
  const std::filesystem::path path = std::filesystem::path(info.dli_fname).parent_path() / file;
  void* handle = dlopen(path.c_str(), RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
  if (handle == nullptr) throw std::runtime_error("cannot load " + path.string() + " (" + what + "): " + dlerror());
  void* symbol = dlsym(handle, entry);
  if (symbol == nullptr) {
    throw std::runtime_error(path.string() + " has no " + entry + " (a file of another build?)");
  }
  return symbol;
}

}  // namespace occloop
