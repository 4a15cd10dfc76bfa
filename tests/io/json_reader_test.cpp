#include "softdrone/io/json_reader.hpp"

#include <gtest/gtest.h>

namespace softdrone {
namespace {
JsonReader reader(const char* text) {
  return JsonReader(nlohmann::json::parse(text), "f.json");
}

TEST(JsonReader, UnknownKeysAreErrorsNamingTheKey) {
  auto r = reader(R"({"a": 1, "typo": 2})");
  EXPECT_EQ(r.number("a"), 1.0);
  try {
    r.finish();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.json: typo: unknown key (is it a typo?)");
  }
}

TEST(JsonReader, RangeAndTypeErrorsNameFieldAndRange) {
  auto r = reader(R"({"o": {"x": -1, "s": 3}})");
  auto o = r.object("o");
  try {
    o.number("x", Range::positive());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.json: o.x: value -1 is outside the allowed range (0, inf)");
  }
  EXPECT_THROW(o.string("s"), InputError);
  EXPECT_THROW(o.number("missing"), InputError);
}

TEST(JsonReader, PathsAreRelativeToTheFile) {
  JsonReader r(nlohmann::json::parse(R"({"mesh": "m.msh"})"), "/data/scenes/s.json");
  EXPECT_EQ(r.path("mesh"), std::filesystem::path("/data/scenes/m.msh"));
}
}  // namespace
}  // namespace softdrone
