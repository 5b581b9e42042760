// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/json_duplicate_key.h"

#include <vector>

#include <QHash>

namespace koopinv {

namespace {

/// An open object or array.
struct Container {
  bool object = false;
  QString path;
  QHash<QString, qsizetype> keys;  ///< an object's keys so far, and where each was
  bool expectKey = false;          ///< an object's next string is a key
  QString lastKey;                 ///< an object's key whose value comes next
  qsizetype index = 0;             ///< an array's element being read
};

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return 0;
}

/// The string whose opening quote is at `i`, decoded; `i` ends after its closing quote.
QString readString(const QByteArray& json, qsizetype& i) {
  QString text;
  QByteArray raw;  // UTF-8 bytes not yet decoded
  const auto flush = [&] {
    text += QString::fromUtf8(raw);
    raw.clear();
  };
  ++i;
  while (i < json.size() && json[i] != '"') {
    if (json[i] != '\\') {
      raw += json[i++];
      continue;
    }
    flush();
    const char escape = i + 1 < json.size() ? json[i + 1] : '\0';
    i += 2;
    switch (escape) {
      case 'b': text += QChar('\b'); break;
      case 'f': text += QChar('\f'); break;
      case 'n': text += QChar('\n'); break;
      case 'r': text += QChar('\r'); break;
      case 't': text += QChar('\t'); break;
      case 'u': {
        char16_t unit = 0;
        for (int k = 0; k < 4 && i < json.size(); ++k, ++i) unit = static_cast<char16_t>(unit * 16 + hexDigit(json[i]));
        text += QChar(unit);  // a surrogate pair arrives as two escapes, two units
        break;
      }
      default: text += QChar::fromLatin1(escape); break;  // \" \\ \/
    }
  }
  flush();
  ++i;  // the closing quote
  return text;
}

}  // namespace

std::optional<DuplicateKey> firstDuplicateKey(const QByteArray& json) {
  std::vector<Container> open;
  // The path of the value about to start inside the innermost container.
  const auto childPath = [&]() -> QString {
    if (open.empty()) return QString();
    const Container& c = open.back();
    if (c.object) return c.path.isEmpty() ? c.lastKey : c.path + '.' + c.lastKey;
    return c.path + '[' + QString::number(c.index) + ']';
  };
  qsizetype i = 0;
  while (i < json.size()) {
    const char c = json[i];
    if (c == '"') {
      const qsizetype start = i;
      const QString text = readString(json, i);
      if (!open.empty() && open.back().object && open.back().expectKey) {
        Container& object = open.back();
        if (const auto seen = object.keys.constFind(text); seen != object.keys.constEnd())
          return DuplicateKey{object.path, text, start, seen.value()};
        object.keys.insert(text, start);
        object.lastKey = text;
        object.expectKey = false;
      }
      continue;
    }
    if (c == '{' || c == '[') {
      Container container;
      container.object = c == '{';
      container.path = childPath();
      container.expectKey = container.object;
      open.push_back(std::move(container));
    } else if (c == '}' || c == ']') {
      if (!open.empty()) open.pop_back();
    } else if (c == ',' && !open.empty()) {
      if (open.back().object)
        open.back().expectKey = true;
      else
        ++open.back().index;
    }
    ++i;
  }
  return std::nullopt;
}

}  // namespace koopinv
