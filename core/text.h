// Small text helpers shared by the modules (one of each).
#pragma once

#include <cstddef>
#include <string_view>

namespace ofn::core {

/// `s` without leading and trailing white space (std::isspace: space, \t, \n, \v, \f, \r).
std::string_view trim(std::string_view s);

/// The length (1-4) of the well-formed UTF-8 character that starts at byte `i` of `s`, or 0 if
/// none does there: a stray continuation byte, a truncated sequence, an overlong form, a
/// surrogate (U+D800-U+DFFF) or a code point above U+10FFFF. `i` must be below `s.size()`.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i);

}  // namespace ofn::core
