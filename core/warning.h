// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file warning.h
/// A warning about a result (diagnostics.h): a stable code and a message naming the study-file
/// fields and what to change.

#include <string>

namespace koopinv {

struct Warning {
  std::string code;
  std::string message;
};

}  // namespace koopinv
