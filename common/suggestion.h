// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file suggestion.h
/// "Did you mean ...?": the name closest to a mistyped one, for unknown study-file keys,
/// command-line options and commands alike.
///
/// Names are compared folded: lower case, with '-' and '_' the same character. The distance is
/// the optimal-string-alignment form of the Damerau-Levenshtein distance (insertions,
/// deletions, substitutions and transpositions of two adjacent characters, each counting 1;
/// no substring is edited twice). A name is suggested when, folded, it equals the typed one, or
/// when the distance d satisfies d <= 2 and 2 d < the length of the longer of the two: "horizn"
/// gives "horizon" (d = 1), "rn" gives "run" (d = 1), but "D" gives no "A" (d = 1 is half of a
/// one-letter name).

#include <optional>

#include <QString>
#include <QStringList>

namespace koopinv {

/// The Damerau-Levenshtein distance (optimal string alignment) between `a` and `b`, comparing
/// UTF-16 code units as they are (no folding).
int editDistance(const QString& a, const QString& b);

/// The name of `names` closest to `typed` (folded as above) when it is close enough; of names
/// equally close, the first. None when `typed` is itself one of `names`.
std::optional<QString> closestName(const QString& typed, const QStringList& names);

}  // namespace koopinv
