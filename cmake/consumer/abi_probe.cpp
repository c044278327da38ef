// Compiled (syntax only) by test_consumer.cmake with matching and with
// mismatched instruction-set flags: nhdiff/abi.hpp must refuse the latter.
#include <nhdiff/geometry/types.hpp>
int main() { return 0; }
