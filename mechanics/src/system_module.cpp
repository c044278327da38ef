// load_system_module (system_module.hpp): dlopen, the two exported symbols,
// the ABI comparison.
#include "nhdiff/mechanics/system_module.hpp"

#include <dlfcn.h>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

std::vector<SystemInfo> load_system_module(const std::string& path) {
  const std::string what = "system module '" + path + "'";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(what + ": no such file");
  // RTLD_LOCAL: the module's own copy of the library binds to itself, never
  // to this process's symbols (nhdiff_add_system_module also makes the
  // static libraries' symbols local to it).
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    throw InputError(what + ": cannot be loaded: " + (e ? e : "unknown dlopen error"));
  }
  using AbiFn = const char* (*)();
  using SystemsFn = void (*)(std::vector<SystemInfo>*);
  auto abi = reinterpret_cast<AbiFn>(dlsym(handle, "nhdiff_system_module_abi"));
  auto systems = reinterpret_cast<SystemsFn>(dlsym(handle, "nhdiff_system_module_systems"));
  if (!abi || !systems) {
    dlclose(handle);
    throw InputError(what +
                     ": not an nhdiff system module (it exports no "
                     "nhdiff_system_module_systems; define NHDIFF_SYSTEM_MODULE(...) of "
                     "nhdiff/mechanics/system_module.hpp and build it with "
                     "nhdiff_add_system_module)");
  }
  const std::string theirs = abi(), ours = system_module_abi();
  if (theirs != ours) {
    dlclose(handle);
    throw InputError(what +
                     ": built for another nhdiff ABI; rebuild it against this nhdiff "
                     "package (nhdiff_add_system_module takes the package's flags)\n  module:  " +
                     theirs + "\n  library: " + ours);
  }
  std::vector<SystemInfo> out;
  try {
    systems(&out);
  } catch (const std::exception& e) {
    // The module stays loaded: the exception object may live in its code.
    throw InputError(what + ": building its entries failed: " + e.what());
  }
  if (out.empty()) throw InputError(what + ": exports no system");
  // Never dlclose from here on: every hook of `out` is code of the module.
  return out;
}

}  // namespace nhdiff::mechanics
