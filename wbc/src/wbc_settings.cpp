#include "pmpc_wbc/wbc_settings.h"

#include <stdexcept>

namespace pmpc::wbc {

WbcResolution parseWbcResolution(const std::string& name) {
  if (name == "weighted") {
    return WbcResolution::kWeighted;
  }
  if (name == "hierarchical") {
    return WbcResolution::kHierarchical;
  }
  throw std::invalid_argument("unknown WBC resolution '" + name +
                              "' (expected weighted or hierarchical)");
}

const char* toString(WbcResolution resolution) {
  return resolution == WbcResolution::kWeighted ? "weighted" : "hierarchical";
}

}  // namespace pmpc::wbc
