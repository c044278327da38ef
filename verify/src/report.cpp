// Rendering of the reproduction ledger and errata (nhdiff report).
#include "nhdiff/verify/report.hpp"
