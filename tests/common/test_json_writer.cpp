#include <gtest/gtest.h>

#include <cmath>

#include "common/json_writer.h"

using canyon::JsonWriter;

TEST(JsonWriter, NestedObjectsArraysAndEscaping) {
  JsonWriter j;
  j.beginObject().value("name", "a\"b\\c\n").value("n", 3).value("x", 1.5).value("ok", true);
  j.beginArray("list").element(1.0).element("s").endArray();
  j.beginObject("empty").endObject();
  j.value("nan", std::nan(""));
  j.endObject();
  const std::string s = j.str();
  EXPECT_NE(s.find("\"name\": \"a\\\"b\\\\c\\n\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"n\": 3"), std::string::npos);
  EXPECT_NE(s.find("\"x\": 1.5"), std::string::npos);
  EXPECT_NE(s.find("\"empty\": {}"), std::string::npos);
  EXPECT_NE(s.find("\"nan\": null"), std::string::npos);
  EXPECT_EQ(s.front(), '{');
  EXPECT_EQ(s.substr(s.size() - 2), "}\n");
}

TEST(JsonWriter, ControlCharactersAreEscaped) {
  EXPECT_EQ(JsonWriter::escape(std::string("\x01", 1)), "\"\\u0001\"");
}
