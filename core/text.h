// Small text helpers shared by the modules (one of each).
#pragma once

#include <string_view>

namespace ofn::core {

/// `s` without leading and trailing white space (std::isspace: space, \t, \n, \v, \f, \r).
std::string_view trim(std::string_view s);

}  // namespace ofn::core
