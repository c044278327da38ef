#pragma once
// A compiled system as a module that a running program loads (issue 23
// item 2): the registry entries (SystemInfo) of a shared object built from
// your own source, so that Python (`nhdiff.load_systems(path)`) offers them
// as it offers the built-in systems.
//
// In your source, beside (or instead of) main():
//
//   static mechanics::SystemInfo my_system() {
//     return mechanics::chaplygin_system_info({...}, [](const mechanics::ParamMap& p) {...});
//   }
//   NHDIFF_SYSTEM_MODULE(my_system())          // one or more entries
//
// and in CMake, after find_package(nhdiff):
//
//   nhdiff_add_system_module(my_system my_system.cpp)   # → my_system.so
//
// The module exports two C functions: its ABI tag and its entries.  The
// loader (load_system_module) compares the tag with its own and refuses a
// module built by another compiler, with other instruction-set flags, for
// another Eigen or with another layout of the registry types: objects of
// these types cross the boundary, so both sides must agree on them.  The
// instruction-set flags are also checked at compile time (nhdiff/abi.hpp).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "nhdiff/abi.hpp"
#include "nhdiff/mechanics/system_info.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::mechanics {

/// The ABI tag of this translation unit: module format, compiler, the
/// instruction-set flags and Eigen version the nhdiff build used, the C++
/// library ABI and the sizes of the types that cross the boundary.  Inline,
/// so a module and the loader each compute it with their own compiler.
inline std::string system_module_abi() {
  std::string t = "nhdiff-system-module/1; compiler ";
  t += __VERSION__;
  t += "; flags ";
  t += NHDIFF_ABI_ARCH_FLAGS;
  t += "; eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
       std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION);
#ifdef _GLIBCXX_USE_CXX11_ABI
  t += "; cxx11-abi " + std::to_string(_GLIBCXX_USE_CXX11_ABI);
#endif
  t += "; sizes " + std::to_string(sizeof(SystemInfo)) + " " +
       std::to_string(sizeof(SimulationSpec)) + " " + std::to_string(sizeof(DriftResult)) + " " +
       std::to_string(sizeof(MeasureResult)) + " " + std::to_string(sizeof(PlanResult)) + " " +
       std::to_string(sizeof(ChaplyginDescription)) + " " + std::to_string(sizeof(ErasedChaplygin));
  return t;
}

/// The entries of the module at `path` (a shared object built with
/// NHDIFF_SYSTEM_MODULE).  The module stays loaded for the life of the
/// process: the entries' hooks are its code.  InputError, naming the path,
/// when the file is missing or cannot be loaded, is not a system module,
/// was built for another ABI (both tags in the message), exports no entry,
/// or when building its entries throws (the reason appended).
std::vector<SystemInfo> load_system_module(const std::string& path);

}  // namespace nhdiff::mechanics

/// Exports the entries given (expressions of type SystemInfo, evaluated at
/// each load) and the module's ABI tag.  Use once per module, at namespace
/// scope.
#define NHDIFF_SYSTEM_MODULE(...)                                                            \
  extern "C" __attribute__((visibility("default"))) const char* nhdiff_system_module_abi() { \
    static const std::string tag = ::nhdiff::mechanics::system_module_abi();                 \
    return tag.c_str();                                                                      \
  }                                                                                          \
  extern "C" __attribute__((visibility("default"))) void nhdiff_system_module_systems(       \
      std::vector<::nhdiff::mechanics::SystemInfo>* out) {                                   \
    *out = std::vector<::nhdiff::mechanics::SystemInfo>{__VA_ARGS__};                        \
  }                                                                                          \
  static_assert(true, "NHDIFF_SYSTEM_MODULE ends with a semicolon")
