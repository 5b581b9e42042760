// SPDX-License-Identifier: GPL-3.0-or-later
// common/json_duplicate_key.h: the first key an object holds twice, where QJsonDocument keeps
// the last one silently.

#include <gtest/gtest.h>

#include <QJsonDocument>

#include "common/json_duplicate_key.h"

namespace koopinv {
namespace {

/// The duplicate of `text`, checking first that Qt reads it as valid JSON (the scan's premise).
std::optional<DuplicateKey> duplicateOf(const QByteArray& text) {
  QJsonParseError error;
  QJsonDocument::fromJson(text, &error);
  EXPECT_EQ(error.error, QJsonParseError::NoError) << text.toStdString();
  return firstDuplicateKey(text);
}

TEST(JsonDuplicateKey, FindsTheSecondOccurrenceAndNamesItsObject) {
  const QByteArray text = R"({"plant": {"A": [[1]], "B": [1], "A": [[2]]}})";
  const std::optional<DuplicateKey> d = duplicateOf(text);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "plant");
  EXPECT_EQ(d->key, "A");
  EXPECT_EQ(d->first, text.indexOf("\"A\""));
  EXPECT_EQ(d->offset, text.lastIndexOf("\"A\""));
}

TEST(JsonDuplicateKey, AtTheTopAndInsideArraysOfObjects) {
  std::optional<DuplicateKey> d = duplicateOf(R"({"name": "a", "seed": 1, "name": "b"})");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "");
  EXPECT_EQ(d->key, "name");
  d = duplicateOf(R"({"cases": [{"label": "a"}, {"label": "b", "identification": {"repetitions": 5, "repetitions": 6}}]})");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "cases[1].identification");
  EXPECT_EQ(d->key, "repetitions");
  // Arrays nested in arrays count their own elements.
  d = duplicateOf(R"({"a": [[1, {"x": 1}], [2, 3, {"y": 1, "y": 2}]]})");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "a[1][2]");
  EXPECT_EQ(d->key, "y");
}

TEST(JsonDuplicateKey, KeysAreComparedAsDecoded) {
  // "\u0041" is "A"; Qt reads both as the one key A.
  std::optional<DuplicateKey> d = duplicateOf(R"({"A": 1, "\u0041": 2})");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "A");
  d = duplicateOf(R"({"a\"b": 1, "a\u0022b": 2})");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, "a\"b");
  d = duplicateOf("{\"\\ud83d\\ude00\": 1, \"\xf0\x9f\x98\x80\": 2}");  // a surrogate pair and its UTF-8
  ASSERT_TRUE(d);
  EXPECT_EQ(d->key, QString::fromUtf8("\xf0\x9f\x98\x80"));
}

TEST(JsonDuplicateKey, NoneWhenEveryObjectsKeysDiffer) {
  EXPECT_FALSE(duplicateOf("{}"));
  EXPECT_FALSE(duplicateOf("[1, 2, 2]"));
  // The same key in sibling and nested objects, in strings that look like JSON, escaped
  // quotes and backslashes before a closing quote: no duplicate.
  EXPECT_FALSE(duplicateOf(R"({"w": 1, "d": {"w": 2, "d": {"w": 3}}, "e": {"w": 4}})"));
  EXPECT_FALSE(duplicateOf(R"({"cases": [{"label": "a"}, {"label": "b"}]})"));
  EXPECT_FALSE(duplicateOf(R"({"note": "{\"note\": 1, \"note\": 2}", "x": "}]", "y": "\\", "z": "a,\"x\":"})"));
  EXPECT_FALSE(duplicateOf(R"({"a": "x", "A": "y", "a ": "z"})"));  // keys are case-sensitive
  EXPECT_FALSE(duplicateOf("\xef\xbb\xbf{\"a\": 1, \"b\": [true, false, null, -1.5e3]}"));
}

}  // namespace
}  // namespace koopinv
