#include <sstream>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff {

std::string format_point(const VecX& q) {
  std::ostringstream os;
  os.precision(6);
  os << "(";
  for (int i = 0; i < q.size(); ++i) os << (i ? ", " : "") << q(i);
  os << ")";
  return os.str();
}

}  // namespace nhdiff
