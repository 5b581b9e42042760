// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Numbers in messages: the shortest text that reads back to the same double (0.015, not
/// 0.014999999999999999).

#include <charconv>
#include <string>

namespace koopinv {

inline std::string numberText(double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

}  // namespace koopinv
