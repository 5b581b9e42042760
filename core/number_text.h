// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Numbers in messages: the shortest text that reads back to the same double (0.015, not
/// 0.014999999999999999); pole and zero locations with six significant digits.

#include <charconv>
#include <cmath>
#include <complex>
#include <sstream>
#include <string>

namespace koopinv {

inline std::string numberText(double value) {
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

/// "0.5 - 1.32288j": six significant digits, and parts below 1e-12 shown as 0 (pole and zero
/// locations carry round-off beyond that).
inline std::string complexText(std::complex<double> z) {
  const auto clean = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
  z = {clean(z.real()), clean(z.imag())};
  std::ostringstream out;
  out.precision(6);
  out << z.real();
  if (z.imag() != 0.0) out << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "j";
  return out.str();
}

}  // namespace koopinv
