#include "nhdiff/mechanics/systems/rolling_disk.hpp"

#include <sstream>

#include "nhdiff/mechanics/chaplygin_model.hpp"

namespace nhdiff::mechanics {

void validate(const RollingDiskParams& p) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "rolling_disk: parameter " << name << " = " << v
         << " must be positive (the metric is singular otherwise)";
      throw InputError(os.str());
    }
  };
  pos(p.m, "m");
  pos(p.R, "R");
  pos(p.I, "I");
  pos(p.J, "J");
}

std::unique_ptr<ChaplyginModel> make_rolling_disk_model(const RollingDiskParams& p) {
  validate(p);
  return make_chaplygin_model(RollingDiskSystem{p});
}

}  // namespace nhdiff::mechanics
