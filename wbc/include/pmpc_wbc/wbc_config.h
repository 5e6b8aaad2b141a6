#pragma once

#include <string>

#include "pmpc_wbc/wbc_settings.h"

namespace pmpc::wbc {

/// Reads config/wbc.yaml (or `yamlPath`) with pmpc_config's strict loader: missing keys,
/// unknown keys and out-of-range values are ConfigErrors naming file, key and range.
WbcSettings loadWbcSettings(const std::string& yamlPath);
WbcSettings loadWbcSettings();

}  // namespace pmpc::wbc
