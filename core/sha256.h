// SHA-256 of a byte string, as lowercase hex (FIPS 180-4). Used for `scenario_sha256`.
#pragma once

#include <string>
#include <string_view>

namespace ofn::core {

std::string sha256_hex(std::string_view data);

}  // namespace ofn::core
