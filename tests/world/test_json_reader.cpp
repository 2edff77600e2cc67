#include "world/json_reader.hpp"

#include <gtest/gtest.h>

#include "rearrange/core/decimal.hpp"
#include "support/error_of.hpp"
#include "support/temp_dir.hpp"

using namespace rearrange;
using namespace rearrange::world;

using rearrange::testing::contains;
using rearrange::testing::errorOf;

TEST(ParseJson, SyntaxErrorNamesFileLineAndColumn) {
  const Error e = errorOf([] { parseJson("{\n  \"a\": 1,\n  \"b\": x\n}", "f.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_EQ(e.source(), "f.json");
  EXPECT_TRUE(contains(e.reason(), "line 3 column 8")) << e.reason();
}

TEST(ParseJson, EmptyAndBlankTextsAreParseErrors) {
  EXPECT_EQ(errorOf([] { parseJson("", "f.json"); }).kind(), ErrorKind::Parse);
  const Error e = errorOf([] { parseJson(" \n\t ", "f.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.reason(), "empty")) << e.reason();
}

TEST(ParseJson, TruncatedDocumentIsParseError) {
  const Error e = errorOf([] { parseJson("{\"a\": [1, 2", "f.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.reason(), "line 1")) << e.reason();
}

TEST(ParseJson, OverflowingNumberIsNonFiniteWithItsLocation) {
  const Error e = errorOf([] { parseJson("{\"a\": 1,\n \"b\": -1e400}", "f.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::NonFinite);
  EXPECT_TRUE(contains(e.reason(), "line 2 column 7")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "1e400")) << e.reason();
}

TEST(ParseJson, AnErrorQuotesALongTokenInPart) {
  // Before: the error quoted the whole token, a 12-million-digit number made a 12 MB message.
  const Error number = errorOf([] { parseJson("[" + std::string(100'000, '9') + "]", "n.json"); });
  EXPECT_EQ(number.kind(), ErrorKind::NonFinite);
  EXPECT_LT(std::string(number.what()).size(), 400u) << std::string(number.what()).substr(0, 400);
  EXPECT_TRUE(contains(number.what(), "(100000 bytes)")) << number.what();
  const Error text = errorOf([] { parseJson("[\"" + std::string(100'000, 'a'), "s.json"); });
  EXPECT_EQ(text.kind(), ErrorKind::Parse);
  EXPECT_LT(std::string(text.what()).size(), 400u) << std::string(text.what()).substr(0, 400);
}

TEST(ParseJson, NanAndInfinityLiteralsAreNonFiniteWithTheirLocation) {
  for (const std::string literal : {"NaN", "nan", "Infinity", "-Infinity", "inf"}) {
    const Error e = errorOf([&] { parseJson("{\"a\": 1,\n \"b\": " + literal + "}", "f.json"); });
    EXPECT_EQ(e.kind(), ErrorKind::NonFinite) << literal << ": " << e.reason();
    EXPECT_TRUE(contains(e.reason(), "finite")) << e.reason();
    EXPECT_TRUE(contains(e.reason(), "line 2")) << e.reason();
  }
  // Other bad words stay syntax errors.
  EXPECT_EQ(errorOf([] { parseJson("{\"a\": nope}", "f.json"); }).kind(), ErrorKind::Parse);
}

TEST(ParseJson, DuplicateKeyIsParseErrorNamingItsPath) {
  const Error e = errorOf(
      [] { parseJson(R"({"objects": [{"name": "a"}, {"name": "b", "name": "c"}]})", "f"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.reason(), "'name'")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "objects[1]")) << e.reason();
  // The same key in different objects is fine.
  EXPECT_NO_THROW(parseJson(R"({"a": {"x": 1}, "b": {"x": 2}})", "f"));
}

TEST(ReadJsonFile, MissingFileIsIo) {
  rearrange::testing::TempDir dir;
  EXPECT_EQ(errorOf([&] { readJsonFile(dir.file("none.json")); }).kind(), ErrorKind::Io);
  EXPECT_EQ(readJsonFile(dir.write("ok.json", R"({"k": [1, 2]})"))["k"][1], 2);
}

TEST(JsonReader, FieldsCarryTheirPath) {
  const nlohmann::json doc = parseJson(R"({"objects": [{"start": {"x": "abc"}}]})", "p.json");
  const JsonReader root(doc, "p.json");
  const JsonReader x = root.field("objects").elements()[0].field("start").field("x");
  EXPECT_EQ(x.path(), "objects[0].start.x");
  const Error e = errorOf([&] { x.number(); });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_EQ(e.source(), "p.json");
  EXPECT_TRUE(contains(e.reason(), "objects[0].start.x")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "string")) << e.reason();
}

TEST(JsonReader, MissingAndUnknownFieldsAreSchemaErrors) {
  const nlohmann::json doc = parseJson(R"({"radius": 1, "hieght": 2})", "t.json");
  const JsonReader root(doc, "t.json");
  const Error missing = errorOf([&] { root.field("height"); });
  EXPECT_EQ(missing.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(missing.reason(), "'height'")) << missing.reason();
  const Error unknown = errorOf([&] { root.allowOnly({"radius", "height"}); });
  EXPECT_EQ(unknown.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(unknown.reason(), "'hieght'")) << unknown.reason();
  EXPECT_NO_THROW(root.allowOnly({"radius", "hieght"}));
  EXPECT_FALSE(root.optionalField("height").has_value());
  EXPECT_TRUE(root.has("radius"));
}

TEST(JsonReader, NumbersAreCheckedForTypeRangeAndMagnitude) {
  const nlohmann::json doc = parseJson(
      R"({"b": true, "big": 1e300, "neg": -2, "frac": 2.5, "ok": 0.25, "seed": 18446744073709551615})",
      "n.json");
  const JsonReader root(doc, "n.json");
  EXPECT_EQ(errorOf([&] { root.field("b").number(); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("big").number(); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("neg").positiveNumber(); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("neg").nonNegativeNumber(); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("ok").number(0.5, 1.0); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("frac").integer(0, 10); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("neg").integer(0, 10); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("neg").unsignedInteger(); }).kind(), ErrorKind::Schema);
  // 30 digits would become a double: out of range as written, with its path, when parsed
  // (18446744073709551616 was echoed as 1.8446744073709552e+19).
  const Error digits = errorOf(
      [&] { parseJson(R"({"a": [1, {"digits": 123456789012345678901234567890}]})", "n.json"); });
  EXPECT_EQ(digits.kind(), ErrorKind::Schema);
  EXPECT_EQ(digits.reason(),
            "a[1].digits: 123456789012345678901234567890 is out of range: an integer of a JSON "
            "file lies within 64 bits, in [-9223372036854775808, 18446744073709551615]");
  EXPECT_EQ(root.field("neg").integer(-5, 5), -2);
  EXPECT_EQ(root.field("ok").number(0.0, 1.0), 0.25);
  EXPECT_EQ(root.field("seed").unsignedInteger(), 18446744073709551615ull);
}

TEST(JsonReader, ANumberBelowTheSmallestNormalDoubleIsRefusedAsWritten) {
  // Before: a problem's "z": 1e-320 and a planning file's home value were taken, though the
  // command line and the SRDF refuse such numbers: they are not read as written.
  for (const std::string number : {"1e-320", "-4.9e-324", "1e-400"}) {
    const Error e = errorOf([&] { parseJson(R"({"pose": {"z": )" + number + "}}", "p.json"); });
    EXPECT_EQ(e.kind(), ErrorKind::Schema) << number;
    EXPECT_EQ(e.reason(), "pose.z: " + number + " is " + underflowReason()) << number;
  }
  for (const std::string number : {"0.0", "0e-400", "2.3e-308", "-1e-300"})
    EXPECT_NO_THROW(parseJson(R"({"z": )" + number + "}", "p.json")) << number;
}

TEST(JsonReader, ACountOrIndexTakesNoSign) {
  // Before: a plan's "object": -0 was object 0 (the command line's `--shard -0/2` too).
  const nlohmann::json doc = parseJson(R"({"z": -0, "one": 1})", "s.json");
  const JsonReader root(doc, "s.json");
  for (const Error& e : {errorOf([&] { root.field("z").integer(0, 10); }),
                         errorOf([&] { root.field("z").unsignedInteger(); })}) {
    EXPECT_EQ(e.kind(), ErrorKind::Schema);
    EXPECT_EQ(e.reason(), "z: -0 has a sign; a count or an index is written in digits alone");
  }
  EXPECT_EQ(root.field("z").integer(-5, 5), 0);  // where negative values are allowed
  EXPECT_EQ(root.field("z").number(), 0.0);
  EXPECT_EQ(root.field("one").integer(0, 10), 1);
}

TEST(JsonReader, NonFiniteValuesBuiltInCodeAreRejected) {
  const nlohmann::json doc = {{"x", std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_EQ(errorOf([&] { JsonReader(doc, "c").field("x").number(); }).kind(),
            ErrorKind::NonFinite);
}

TEST(JsonReader, NumberArraysHaveTheExpectedSize) {
  const nlohmann::json doc = parseJson(R"({"v": [1, 2, 3], "s": "x", "m": [1, "2"]})", "a.json");
  const JsonReader root(doc, "a.json");
  EXPECT_EQ(root.field("v").numbers(3), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(root.field("v").numbers().size(), 3);
  EXPECT_EQ(errorOf([&] { root.field("v").numbers(2); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("s").numbers(); }).kind(), ErrorKind::Schema);
  const Error e = errorOf([&] { root.field("m").numbers(); });
  EXPECT_TRUE(contains(e.reason(), "m[1]")) << e.reason();
}

TEST(JsonReader, StringsAndBooleans) {
  const nlohmann::json doc = parseJson(R"({"s": "", "t": "name", "b": false, "n": 1})", "s.json");
  const JsonReader root(doc, "s.json");
  EXPECT_EQ(errorOf([&] { root.field("s").string(); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(root.field("t").string(), "name");
  EXPECT_FALSE(root.field("b").boolean());
  EXPECT_EQ(errorOf([&] { root.field("n").boolean(); }).kind(), ErrorKind::Schema);
  EXPECT_EQ(errorOf([&] { root.field("n").string(); }).kind(), ErrorKind::Schema);
}

TEST(JsonReader, AStringHoldingANulIsRefusedWithItsPath) {
  // Before: "a.obj\u0000x" was read whole, then opened as a.obj (the C interfaces stop at NUL).
  const nlohmann::json doc = parseJson(R"({"file": "a.obj\u0000x"})", "f.json");
  const Error e = errorOf([&] { JsonReader(doc, "f.json").field("file").string(); });
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_TRUE(contains(e.what(), "f.json: file: the string holds a NUL character")) << e.what();
}

TEST(JsonReader, NestingBeyondTheDepthBoundIsRefusedBeforeItIsBuilt) {
  // Before: 30 M nested '[' took 31 s and 5 GB before the schema error.
  const std::string deep(2'000'000, '[');
  const Error e = errorOf([&] { parseJson(deep, "deep.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.what(), "deep.json: objects and arrays nested more than 256 deep"))
      << e.what();
  // As deep as the bound is still read.
  const std::string atBound = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_TRUE(parseJson(atBound, "ok.json").is_array());
}

TEST(ParseJson, ADuplicateKeyIsNamedByItsPathAmongManyObjects) {
  // 200 000 objects in one array: the check runs as a pass of its own, linear in the text
  // (nlohmann's callback parser rescans the array at every closed object).
  std::string text = R"({"runs": [)";
  for (int i = 0; i < 200'000; ++i) text += R"({"k": 1},)";
  text += R"({"k": 1, "k": 2}]})";
  const Error e = errorOf([&] { parseJson(text, "many.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.what(), "many.json: duplicate key 'k' in runs[200000]")) << e.what();
  text.replace(text.rfind(R"("k": 2)"), 6, R"("j": 2)");
  const nlohmann::json parsed = parseJson(text, "many.json");
  EXPECT_EQ(parsed.at("runs").size(), 200'001u);
  EXPECT_EQ(parsed.at("runs").back().at("j"), 2);
}

// The parser stops at a NUL byte as at the end of its input; what follows must not be ignored.
TEST(ParseJson, AUtf16FileIsSaidToBeOne) {
  // Before: "line 1 column 4: a NUL byte", where the XML checker names UTF-16 and the conversion.
  std::string utf16 = "\xFF\xFE";
  for (const char c : std::string("{\"version\": 1}")) utf16 += std::string{c, '\0'};
  EXPECT_EQ(errorOf([&] { parseJson(utf16, "p.json"); }).reason(),
            "the text is UTF-16 (little-endian, with a byte-order mark); a JSON file is read as "
            "UTF-8: convert it (iconv -f UTF-16 -t UTF-8)");
  std::string bigEndian;
  for (const char c : std::string("{}")) bigEndian += std::string{'\0', c};
  EXPECT_EQ(errorOf([&] { parseJson(bigEndian, "p.json"); }).reason().rfind(
                "the text is UTF-16 (big-endian); ", 0),
            0u);
}

TEST(ParseJson, ANulByteIsAParseErrorWithItsLocation) {
  const std::string text = std::string("{\"a\": 1}\n") + '\0' + "{\"b\": 2}";
  const Error e = errorOf([&] { parseJson(text, "f.json"); });
  EXPECT_EQ(e.kind(), ErrorKind::Parse);
  EXPECT_TRUE(contains(e.reason(), "line 2 column 1")) << e.reason();
  EXPECT_TRUE(contains(e.reason(), "NUL byte")) << e.reason();
}
