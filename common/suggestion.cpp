// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/suggestion.h"

#include <algorithm>
#include <vector>

namespace koopinv {

namespace {

/// Lower case, '-' read as '_'.
QString folded(const QString& name) {
  QString text = name.toLower();
  text.replace(QLatin1Char('-'), QLatin1Char('_'));
  return text;
}

/// The largest distance at which a name of `length` (the longer of the two) is still suggested.
bool closeEnough(int distance, qsizetype length) { return distance <= 2 && 2 * distance < length; }

}  // namespace

int editDistance(const QString& a, const QString& b) {
  const qsizetype m = a.size();
  const qsizetype n = b.size();
  // d[i][j]: the distance between the first i characters of a and the first j of b.
  std::vector<std::vector<int>> d(static_cast<std::size_t>(m + 1), std::vector<int>(static_cast<std::size_t>(n + 1)));
  const auto at = [&](qsizetype i, qsizetype j) -> int& { return d[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]; };
  for (qsizetype i = 0; i <= m; ++i) at(i, 0) = static_cast<int>(i);
  for (qsizetype j = 0; j <= n; ++j) at(0, j) = static_cast<int>(j);
  for (qsizetype i = 1; i <= m; ++i) {
    for (qsizetype j = 1; j <= n; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  }
  return at(m, n);
}

std::optional<QString> closestName(const QString& typed, const QStringList& names) {
  if (names.contains(typed)) return std::nullopt;
  const QString key = folded(typed);
  std::optional<QString> best;
  int bestDistance = 0;
  for (const QString& name : names) {
    const QString candidate = folded(name);
    const int distance = editDistance(key, candidate);
    if (distance != 0 && !closeEnough(distance, std::max(key.size(), candidate.size()))) continue;
    if (!best || distance < bestDistance) {
      best = name;
      bestDistance = distance;
    }
  }
  return best;
}

}  // namespace koopinv
