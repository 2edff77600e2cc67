#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <thread>
#include <unordered_set>

#include "rearrange/core/arrangement.hpp"
#include "rearrange/core/decimal.hpp"
#include "rearrange/core/error.hpp"
#include "rearrange/core/plan.hpp"
#include "rearrange/core/rng.hpp"
#include "rearrange/core/termination.hpp"
#include "rearrange/core/xml_bounds.hpp"

using namespace rearrange;

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform01();
    EXPECT_EQ(x, b.uniform01());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    differs |= (x != c.uniform01());
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, IndexCoversRangeUniformly) {
  Rng rng(7);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 50000; ++i) ++counts[rng.index(5)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(Termination, WorkCapIsSharedByCopies) {
  const Termination t = Termination::afterWork(3);
  const Termination copy = t;
  EXPECT_FALSE(t.shouldStop());
  copy.count(2);
  EXPECT_FALSE(t.shouldStop());
  t.count();
  EXPECT_TRUE(copy.shouldStop());
  EXPECT_EQ(t.work(), 3u);
}

TEST(Termination, DeadlineExpires) {
  EXPECT_TRUE(Termination::afterSeconds(0.0).shouldStop());
  EXPECT_FALSE(Termination::afterSeconds(1000.0).shouldStop());
  EXPECT_FALSE(Termination::never().shouldStop());
  // The earlier deadline wins when both are set.
  EXPECT_TRUE(Termination::afterSeconds(1000.0).withTimeLimit(0.0).shouldStop());
}

// The time left is the earlier deadline's, none is infinite, and a passed one leaves 0.
TEST(Termination, RemainingSecondsAreTheEarlierDeadlines) {
  EXPECT_EQ(Termination::never().remainingSeconds(), std::numeric_limits<double>::infinity());
  const Termination t = Termination::afterSeconds(100).withTimeLimit(10);
  EXPECT_GT(t.remainingSeconds(), 9.0);
  EXPECT_LE(t.remainingSeconds(), 10.0);
  EXPECT_EQ(Termination::afterSeconds(-1).remainingSeconds(), 0.0);
}

TEST(Termination, CancellingOneCopyStopsEveryCopy) {
  const Termination base = Termination::never();
  const Termination derived = base.withTimeLimit(1000.0).withWorkLimit(1000);
  EXPECT_FALSE(derived.shouldStop());
  std::thread([&] { derived.cancel(); }).join();
  EXPECT_TRUE(base.shouldStop());
  EXPECT_TRUE(base.cancelled());
  EXPECT_TRUE(derived.shouldStop());
  EXPECT_TRUE(base.withTimeLimit(1000.0).shouldStop());  // derived after the cancel: still stops
}

TEST(Arrangement, EqualityHashAndDifference) {
  const Arrangement a{1, 2, 3}, b{1, 2, 3}, c{1, 5, 3};
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  std::unordered_set<Arrangement, ArrangementHash> set{a, b, c};
  EXPECT_EQ(set.size(), 2u);
  EXPECT_EQ(a.differingObjects(c), std::vector<ObjectId>{1});
}

TEST(Move, ReversedSwapsAndReversesSegments) {
  Move m;
  m.object = 0;
  m.from = 1;
  m.to = 2;
  m.grasp = 3;
  m.placeGrasp = 5;
  m.transitIn = {Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0)};
  m.transfer = {Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 2.0)};
  m.transitOut = {Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 0.0)};
  const Move r = m.reversed();
  EXPECT_EQ(r.from, 2);
  EXPECT_EQ(r.to, 1);
  EXPECT_EQ(r.grasp, 5);  // picked where it was placed, with the grasp it was placed with
  EXPECT_EQ(r.placeGrasp, 3);
  EXPECT_DOUBLE_EQ(r.transitIn.back()[0], 2.0);
  EXPECT_DOUBLE_EQ(r.transfer.front()[0], 2.0);
  EXPECT_DOUBLE_EQ(r.transfer.back()[0], 1.0);
  EXPECT_DOUBLE_EQ(r.transitOut.front()[0], 1.0);
}

TEST(Error, CarriesSourceKindAndReason) {
  const Error e(ErrorKind::Schema, "scene.json", "field 'objects' is missing");
  EXPECT_EQ(e.kind(), ErrorKind::Schema);
  EXPECT_STREQ(e.what(), "scene.json: field 'objects' is missing");
}

TEST(Termination, AHugeOrInfiniteTimeLimitIsNoLimitNotAnOverflow) {
  // Before: 1e10 s overflowed the nanosecond clock and the deadline lay in the past.
  for (double seconds : {1e10, 1e300, std::numeric_limits<double>::infinity()}) {
    const Termination t = Termination::never().withTimeLimit(seconds);
    EXPECT_FALSE(t.shouldStop()) << seconds;
    EXPECT_FALSE(t.hasDeadline()) << seconds;
  }
  EXPECT_TRUE(Termination::never().withTimeLimit(1e6).hasDeadline());
  EXPECT_TRUE(Termination::never().withTimeLimit(-1.0).shouldStop());
  EXPECT_THROW(Termination::never().withTimeLimit(std::nan("")), Error);
}

TEST(Printable, EscapesControlCharactersAndKeepsUtf8) {
  EXPECT_EQ(printable("c0\nerror: forged\x1b[31m\r\t\x7f"),
            "c0\\nerror: forged\\x1b[31m\\r\\t\\x7f");
  EXPECT_EQ(printable("caf\xc3\xa9 \xc2\x9b"), "caf\xc3\xa9 \\u009b");
  const Error e(ErrorKind::Schema, "a\nb.json", "name 'x\x1b]0;title\x07'");
  EXPECT_EQ(std::string(e.what()), "a\\nb.json: name 'x\\x1b]0;title\\x07'");
}

TEST(Printable, EscapesTheBidirectionalFormatControls) {
  // Before: U+202E (the right-to-left override) in an object name reached the terminal raw and
  // showed the rest of the line reversed.
  EXPECT_EQ(printable("b\xe2\x80\xae" "evil"), "b\\u202eevil");
  EXPECT_EQ(controlsEscaped("\xe2\x80\x8e\xe2\x80\x8f\xe2\x80\xaa\xe2\x81\xa6\xe2\x81\xa9\xd8\x9c"),
            "\\u200e\\u200f\\u202a\\u2066\\u2069\\u061c");
  // Neighbours of the controls are kept: U+2010 (hyphen), U+202F (narrow no-break space), U+2070.
  EXPECT_EQ(controlsEscaped("\xe2\x80\x90\xe2\x80\xaf\xe2\x81\xb0"), "\xe2\x80\x90\xe2\x80\xaf\xe2\x81\xb0");
  // Before: the invisible ones reached the terminal raw, so two names that looked alike differed:
  // U+200B (zero width space), U+2028 (line separator), U+2060 (word joiner), U+FEFF and the tag
  // U+E0041, which JSON writes as a surrogate pair.
  EXPECT_EQ(controlsEscaped("a\xe2\x80\x8b\xe2\x80\xa8\xe2\x81\xa0\xef\xbb\xbf\xf3\xa0\x81\x81z"),
            "a\\u200b\\u2028\\u2060\\ufeff\\udb40\\udc41z");
  EXPECT_EQ(
      nlohmann::json::parse("\"" + controlsEscaped("\xf3\xa0\x81\x81") + "\"").get<std::string>(),
      "\xf3\xa0\x81\x81");
}

TEST(Printable, EscapesEveryByteThatIsNotUtf8) {
  // Before: a lone 0x9b (the 8-bit CSI) reached the terminal raw, and a name of invalid UTF-8
  // made the JSON line throw after the work.
  EXPECT_EQ(printable("a\x9b[2J"), "a\\x9b[2J");
  EXPECT_EQ(utf8Escaped("plan-\xff.json"), "plan-\\xff.json");
  // Overlong, surrogate, beyond U+10FFFF, truncated: each byte escaped; valid 2-4 byte forms kept.
  EXPECT_EQ(utf8Escaped("\xc0\xaf \xed\xa0\x80 \xf4\x90\x80\x80 \xe2\x82"),
            "\\xc0\\xaf \\xed\\xa0\\x80 \\xf4\\x90\\x80\\x80 \\xe2\\x82");
  EXPECT_EQ(utf8Escaped("\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf"),
            "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf");
}

namespace {
// Why checkXmlBounds() refuses `xml` (read as "r.urdf"), or "accepted".
std::string xmlRefusal(const std::string& xml) {
  try {
    checkXmlBounds(xml, "r.urdf");
  } catch (const Error& e) {
    return std::string(e.reason());
  }
  return std::string("accepted");
}
}  // namespace

TEST(XmlBounds, ADoctypeWithDefinitionsIsRefusedSayingSo) {
  // Before: TinyXML read past the internal subset and missed the root: "malformed URDF: Could not
  // find the 'robot' element in the xml file". No entity was ever expanded.
  EXPECT_EQ(xmlRefusal("<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY x \"y\">]>\n<robot/>"),
            "line 2: a DOCTYPE with definitions ('[...]'), which are not read (no entity is "
            "expanded); remove it");
  EXPECT_EQ(xmlRefusal("<!DOCTYPE robot>\n<robot><link name=\"a\"/></robot>"), "accepted");
}

TEST(XmlBounds, TextTheReadersWouldMisreadIsRefusedNamingItsEncodingOrLine) {
  // Before: a UTF-16 URDF was "XML elements nested more than 100 deep", and a file name
  // `base.obj&#0;x` was read as `base.obj` (the readers end a text at a NUL).
  const std::string utf16le("\xFF\xFE<\0r\0/\0>\0", 10);
  EXPECT_EQ(xmlRefusal(utf16le),
            "the text is UTF-16 (little-endian, with a byte-order mark); a robot file is read as "
            "UTF-8: convert it (iconv -f UTF-16 -t UTF-8)");
  EXPECT_NE(xmlRefusal(std::string("\xFE\xFF\0<\0r", 6)).find("UTF-16 (big-endian"),
            std::string::npos);
  EXPECT_NE(xmlRefusal(std::string("\xFF\xFE\0\0<\0\0\0", 8)).find("UTF-32 (little-endian"),
            std::string::npos);
  EXPECT_NE(xmlRefusal(std::string("<\0r\0/\0>\0", 8)).find("UTF-16 (little-endian); "),
            std::string::npos);
  EXPECT_NE(xmlRefusal(std::string("\0\0\0<\0\0\0r", 8)).find("UTF-32 (big-endian); "),
            std::string::npos);
  EXPECT_EQ(xmlRefusal(std::string("<r>\n<a/>\0</r>", 13)),
            "a NUL byte (line 2): XML text holds none, and the readers would end the text there");
  for (const char* nul : {"&#0;", "&#x0;", "&#000;", "&#x00;"})
    EXPECT_EQ(xmlRefusal(std::string("<r>\n<mesh filename=\"a.obj") + nul + "x\"/></r>"),
              std::string("a reference to the character NUL ('") + nul +
                  "', line 2), which XML forbids: the readers would end the text there");
  // A reference without digits is not XML: TinyXML dropped it (`base.obj&#x;` loaded base.obj).
  for (const char* empty : {"&#;", "&#x;"})
    EXPECT_EQ(xmlRefusal(std::string("<r>\n<mesh filename=\"base.obj") + empty + "\"/></r>"),
              std::string("a character reference without digits ('") + empty +
                  "', line 2), which XML forbids: the readers would drop it");
  // A UTF-8 byte-order mark, and references to other characters, are read.
  EXPECT_EQ(xmlRefusal("\xEF\xBB\xBF<r a=\"&#10;&#x30;\"/>"), "accepted");
}

TEST(XmlBounds, AReferenceTinyXmlWouldReadAsAnotherCharacterIsRefused) {
  // Before: TinyXML's 32-bit multiplier dropped a ninth hex digit (`&#x100000000;` was NUL), and
  // without a declaration of UTF-8 it cast `&#256;` to one byte, NUL again.
  const std::string utf8 = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  // The message shows what TinyXML would read of the reference written (it always cited
  // '&#x100000000;').
  for (const auto& [wide, read] :
       std::vector<std::pair<std::string, std::string>>{{"&#x100000000;", "NUL"},
                                                        {"&#x110000;", "U+110000"},
                                                        {"&#1114112;", "U+110000"},
                                                        {"&#4294967296;", "NUL"},
                                                        {"&#99999999999;", "U+4876E7FF"}})
    EXPECT_EQ(xmlRefusal(utf8 + "<r a=\"x" + wide + "\"/>"),
              "a character reference beyond U+10FFFF ('" + wide +
                  "', line 2), which names no character: the readers would take another "
                  "(TinyXML computes it in 32 bits and would read '" + wide + "' as " + read + ")");
  const std::string above = "a reference to a character above U+00FF ('&#256;', line ";
  EXPECT_EQ(xmlRefusal("<r a=\"x&#256;\"/>").rfind(above + "1) in a text not declared UTF-8", 0), 0u);
  for (const char* declaration :
       {"<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>",
        "<?xml version=\"1.0\" x=\"encoding='UTF-8'\" encoding=\"latin1\"?>"})
    EXPECT_EQ(xmlRefusal(std::string(declaration) + "\n<r a=\"&#256;\"/>").rfind(above + "2)", 0), 0u)
        << declaration;
  // Read as UTF-8 (TinyXML writes the character's bytes): leading zeros, any case.
  for (const char* declaration :
       {"<?xml version=\"1.0\"?>", "<?XML version='1.0' encoding='utf8'?>", "\xEF\xBB\xBF",
        "<?xml version=\"1.0\" encoding=\"\"?>"})
    EXPECT_EQ(xmlRefusal(std::string(declaration) + "\n<r a=\"&#256;&#x0000000000010FFFF;&#xe9;\"/>"),
              "accepted")
        << declaration;
  EXPECT_EQ(xmlRefusal("<r a=\"&#255;&#xFF;\"/>"), "accepted");
}

TEST(XmlBounds, BytesThatAreNotUtf8AreRefusedUnlessTheDeclarationNamesAnotherEncoding) {
  // Before: TinyXML, reading UTF-8, stepped over a truncated sequence at the end past the text.
  EXPECT_EQ(xmlRefusal("<?xml version=\"1.0\"?>\n<r a='\xF0"),
            "bytes that are not UTF-8 (line 2: '\\xf0'); a robot file is read as UTF-8 unless its "
            "declaration names another encoding");
  // Undeclared text may meet a declaration later, which switches TinyXML to UTF-8.
  EXPECT_EQ(xmlRefusal("<!-- c --><?xml version=\"1.0\"?><r a=\"\xC3\"/>").rfind("bytes that are "
                                                                          "not UTF-8 (line 1",
                                                                          0),
            0u);
  EXPECT_EQ(xmlRefusal("<r a=\"\xC3\xA9\xE2\x82\xAC\"/>"), "accepted");
  EXPECT_EQ(xmlRefusal("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?><r a=\"M\xFCller\"/>"),
            "accepted");
  EXPECT_EQ(tinyXmlEncoding("<r/>"), TinyXmlEncoding::Undeclared);
  EXPECT_EQ(tinyXmlEncoding("<?xml version='1.0' encoding='latin1'?><r/>"), TinyXmlEncoding::Other);
  EXPECT_EQ(tinyXmlEncoding("\xEF\xBB\xBF<r/>"), TinyXmlEncoding::Utf8);
}

TEST(Decimal, APlainDecimalHasDigitsOnBothSidesOfItsPointAndReadsAsWritten) {
  // Before: ".5e1" and "5." were numbers, and "1e-320" read as a subnormal.
  for (const char* text : {"12", "-0.5", "1e-5", "+2", "0.5E+3"})
    EXPECT_TRUE(isDecimal(text)) << text;
  for (const char* text : {".5", "5.", ".5e1", "-.5", "1e", "0x10", ""})
    EXPECT_FALSE(isDecimal(text)) << text;
  EXPECT_TRUE(underflows("1e-320", decimalValue("1e-320")));
  EXPECT_TRUE(underflows("1e-400", decimalValue("1e-400")));
  EXPECT_FALSE(underflows("0e-400", decimalValue("0e-400")));
  EXPECT_FALSE(underflows("2.3e-308", decimalValue("2.3e-308")));
}
