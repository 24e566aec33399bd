// SHA-256 of a byte string, as lowercase hex (FIPS 180-4), computed by OpenSSL's libcrypto
// (Debian libssl-dev). Used for `scenario_sha256`.
#pragma once

#include <string>
#include <string_view>

namespace ofn::core {

/// Throws std::runtime_error if libcrypto fails (it does not for a valid digest name).
std::string sha256_hex(std::string_view data);

}  // namespace ofn::core
