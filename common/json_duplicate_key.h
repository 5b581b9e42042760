// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file json_duplicate_key.h
/// The first key that one JSON object holds twice. QJsonDocument keeps the last of them and
/// says nothing; a reader of user input calls this on the text it parsed and refuses the
/// document instead.
///
/// The text is scanned once, byte by byte, with a stack of the open objects and arrays: a
/// string after '{' or ',' inside an object is a key, decoded as JSON decodes it (escapes,
/// \uXXXX and surrogate pairs), so "A" and "\u0041" are the same key; strings elsewhere, and
/// numbers and literals, are skipped. The text must already be valid JSON (QJsonDocument
/// accepted it): the scan checks no syntax.

#include <optional>

#include <QByteArray>
#include <QString>

namespace koopinv {

struct DuplicateKey {
  QString path;          ///< the JSON path of the object holding the key ("plant", "cases[1]", "" at the top)
  QString key;           ///< the key, decoded
  qsizetype offset = 0;  ///< byte offset of the second occurrence's opening quote
  qsizetype first = 0;   ///< byte offset of the first occurrence's opening quote
};

/// The first key, in the order of the text, that its object already holds; none when every
/// object's keys differ.
std::optional<DuplicateKey> firstDuplicateKey(const QByteArray& json);

}  // namespace koopinv
