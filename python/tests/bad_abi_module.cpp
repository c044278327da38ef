// A shared object that looks like a system module but carries another ABI
// tag: nhdiff.load_systems must refuse it, with both tags in the message
// (python/tests/test_user_systems.py).  No nhdiff header: its entries are
// never asked for.
extern "C" __attribute__((visibility("default"))) const char* nhdiff_system_module_abi() {
  return "nhdiff-system-module/1; compiler of another build";
}
extern "C" __attribute__((visibility("default"))) void nhdiff_system_module_systems(void*) {}
