// Facts about the XML form of the OPM (sim/opm with sim/xml_lite, expat): the shipped XML message
// gives the KVN message's orbit to the bit; malformed XML and bad keywords are refused with
// the element and its line, as the KVN ones are with the keyword and its line.
#include "sim/opm.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/xml_lite.hpp"

namespace tiltops::sim {
namespace {

const std::string kDir = std::string(TILTOPS_SOURCE_DIR) + "/procedures/orbits/";

TEST(OpmXml, TheShippedXmlMessageIsTheKvnMessage) {
  const Opm x = LoadOpmFile(kDir + "koreasat_116e_xml.opm");
  const Opm k = LoadOpmFile(kDir + "koreasat_116e.opm");
  EXPECT_EQ(x.object_name, "KOREASAT 1");
  EXPECT_EQ(x.version, "2.0");
  EXPECT_EQ(x.originator, k.originator);
  EXPECT_EQ(x.epoch_unix_s, k.epoch_unix_s);
  EXPECT_EQ(x.state.r_m, k.state.r_m);
  EXPECT_EQ(x.state.v_m_s, k.state.v_m_s);
  ASSERT_TRUE(x.has_keplerian);
  const OrbitElements a = OpmElementsFromKeplerian(x), b = OpmElementsFromKeplerian(k);
  EXPECT_EQ(a.i_rad, b.i_rad);
  EXPECT_EQ(a.raan_rad, b.raan_rad);
  EXPECT_EQ(a.nu_rad, b.nu_rad);
  const OrbitElements s = OpmElementsFromState(x);
  EXPECT_NEAR(s.i_rad / a.i_rad, 1.0, 1e-9);  // the two forms of one orbit
  EXPECT_NEAR(s.a_m / a.a_m, 1.0, 1e-9);
}

// A good message, one element a line (line numbers in the comments).
const std::string kGood =
    "<?xml version=\"1.0\"?>\n"                                       // 1
    "<opm id=\"CCSDS_OPM_VERS\" version=\"2.0\">\n"                   // 2
    "<header>\n"                                                      // 3
    "<CREATION_DATE>2026-03-19T18:00:00</CREATION_DATE>\n"            // 4
    "<ORIGINATOR>T &amp; C</ORIGINATOR>\n"                            // 5
    "</header>\n"                                                     // 6
    "<body><segment>\n"                                               // 7
    "<metadata>\n"                                                    // 8
    "<OBJECT_NAME>S</OBJECT_NAME>\n"                                  // 9
    "<OBJECT_ID>1</OBJECT_ID>\n"                                      // 10
    "<CENTER_NAME>EARTH</CENTER_NAME>\n"                              // 11
    "<REF_FRAME>EME2000</REF_FRAME>\n"                                // 12
    "<TIME_SYSTEM>UTC</TIME_SYSTEM>\n"                                // 13
    "</metadata>\n"                                                   // 14
    "<data><stateVector>\n"                                           // 15
    "<EPOCH>2026-03-20T00:00:00.000</EPOCH>\n"                        // 16
    "<X units=\"km\">42164</X>\n"                                     // 17
    "<Y units=\"km\">0</Y>\n"                                         // 18
    "<Z units=\"km\">0</Z>\n"                                         // 19
    "<X_DOT units=\"km/s\">0</X_DOT>\n"                               // 20
    "<Y_DOT units=\"km/s\">3.0746</Y_DOT>\n"                          // 21
    "<Z_DOT units=\"km/s\">0</Z_DOT>\n"                               // 22
    "</stateVector>\n"                                                // 23
    "<keplerianElements>\n"                                           // 24
    "<SEMI_MAJOR_AXIS units=\"km\">42162.182142</SEMI_MAJOR_AXIS>\n"  // 25  the state's orbit
    "<ECCENTRICITY>0.0000431158422</ECCENTRICITY>\n"                  // 26
    "<INCLINATION units=\"deg\">0</INCLINATION>\n"                    // 27
    "<RA_OF_ASC_NODE units=\"deg\">0</RA_OF_ASC_NODE>\n"              // 28
    "<ARG_OF_PERICENTER units=\"deg\">180</ARG_OF_PERICENTER>\n"      // 29
    "<TRUE_ANOMALY units=\"deg\">180</TRUE_ANOMALY>\n"                // 30
    "<GM units=\"km**3/s**2\">398600.4418</GM>\n"                    // 31
    "</keplerianElements>\n"                                          // 32
    "</data></segment></body>\n"                                      // 33
    "</opm>\n";                                                       // 34

TEST(OpmXml, TheGoodMessageParsesWithItsEntities) {
  const Opm o = ParseOpm(kGood, "m.xml");
  EXPECT_EQ(o.originator, "T & C");
  EXPECT_TRUE(o.has_keplerian);
  // Another root is not an OPM (an OEM in XML, say).
  try {
    ParseOpm("<?xml version=\"1.0\"?>\n<oem version=\"2.0\"/>\n", "r.xml");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r.xml:2: <oem> is not an OPM"), std::string::npos) << e.what();
  }
}

TEST(OpmXml, MalformedMessagesAreRefusedWithTheElementAndLine) {
  struct Bad {
    std::string what, from, to;
    int line;
    std::string element;
  };
  const std::vector<Bad> bad = {
      {"mismatched end tag", "</ORIGINATOR>", "</ORIGINATR>", 5, "</ORIGINATR>"},
      {"unclosed element", "<OBJECT_ID>1</OBJECT_ID>", "<OBJECT_ID>1", 14, "</metadata> closes <OBJECT_ID> (opened on line 10)"},
      {"unknown entity", "T &amp; C", "T &and; C", 5, "<ORIGINATOR>"},
      {"bad attribute", "units=\"km\">0</Y>", "units=km>0</Y>", 18, "<Y>"},
      {"duplicate attribute", "<Z units=\"km\">", "<Z units=\"km\" units=\"km\">", 19, "<Z>"},
      {"no space between attributes", "<Z units=\"km\">", "<Z units=\"km\"id=\"z\">", 19, "<Z>"},
      {"no version", "<opm id=\"CCSDS_OPM_VERS\" version=\"2.0\">", "<opm>", 2, "<opm>"},
      {"unknown version", "version=\"2.0\">", "version=\"7.0\">", 2, "CCSDS_OPM_VERS"},
      {"misplaced section", "<body><segment>\n", "<body><segment><header/>\n", 7, "<header>"},
      {"keyword outside its section", "<data><stateVector>\n", "<data><EPOCH>x</EPOCH><stateVector>\n", 15, "<EPOCH>"},
      {"text in a container", "<metadata>\n", "<metadata>loose\n", 8, "<metadata>"},
      {"keyword holding elements", "<OBJECT_ID>1</OBJECT_ID>", "<OBJECT_ID><X>1</X></OBJECT_ID>", 10, "<OBJECT_ID>"},
      {"unknown keyword", "<OBJECT_ID>1</OBJECT_ID>", "<OBJECT_ID>1</OBJECT_ID><FOO>3</FOO>", 10, "FOO"},
      {"wrong unit", "<Z units=\"km\">", "<Z units=\"m\">", 19, "Z"},
      {"not a number", "<Y units=\"km\">0</Y>", "<Y units=\"km\">zero</Y>", 18, "Y"},
      {"another centre", "<CENTER_NAME>EARTH", "<CENTER_NAME>MOON", 11, "CENTER_NAME"},
      {"empty value", "<OBJECT_NAME>S</OBJECT_NAME>", "<OBJECT_NAME></OBJECT_NAME>", 9, "OBJECT_NAME"},
      {"duplicate keyword", "<OBJECT_ID>1</OBJECT_ID>", "<OBJECT_ID>1</OBJECT_ID><OBJECT_ID>2</OBJECT_ID>", 10, "OBJECT_ID"},
      {"hyperbolic Keplerian", "<ECCENTRICITY>0.0000431158422", "<ECCENTRICITY>1.2", 26, "ECCENTRICITY"},
      {"content after the root", "</opm>\n", "</opm>\n<opm/>\n", 35, "<opm>"},
      {"a DOCTYPE", "<?xml version=\"1.0\"?>\n", "<!DOCTYPE opm>\n", 1, "<!DOCTYPE>"},
      {"unclosed comment", "</header>\n", "</header><!-- \n", 6, "<!-- comment"},
  };
  ASSERT_GE(bad.size(), 20u);
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.what);
    std::string text = kGood;
    const auto at = text.find(b.from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, b.from.size(), b.to);
    try {
      ParseOpm(text, "m.xml");
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("m.xml:" + std::to_string(b.line) + ": " + b.element), std::string::npos) << msg;
    }
  }
}

TEST(XmlLite, NestingIsBoundedAndCdataIsText) {
  std::string deep;
  for (int k = 0; k < 40; ++k) deep += "<a>";
  EXPECT_THROW(ParseXml(deep, "d.xml"), std::invalid_argument);
  const XmlElement e = ParseXml("<r x='1'><![CDATA[a<b]]> &#65;</r>", "c.xml");
  EXPECT_EQ(e.text, "a<b A");
  ASSERT_NE(e.Attribute("x"), nullptr);
  EXPECT_EQ(*e.Attribute("x"), "1");
}

std::string XmlRefusal(const std::string& text) {
  try {
    (void)ParseXml(text, "x.xml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// No DTD at all: a DOCTYPE, with or without entity declarations, internal or external,
// is refused where it starts, before anything could expand (billion laughs included).
TEST(XmlLite, DoctypesAndEntityDeclarationsAreRefused) {
  const std::string laughs =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE lolz [\n<!ENTITY lol \"lol\">\n"
      "<!ENTITY lol2 \"&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;\">\n"
      "<!ENTITY lol3 \"&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;\">\n"
      "<!ENTITY lol9 \"&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;&lol3;\">\n]>\n<opm>&lol9;</opm>\n";
  const std::string cases[] = {
      "<!DOCTYPE opm>\n<opm/>",
      "<!DOCTYPE opm SYSTEM \"opm.dtd\">\n<opm/>",
      "<!DOCTYPE opm [<!ENTITY x \"y\">]>\n<opm>&x;</opm>",
      "<!DOCTYPE opm [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>\n<opm>&x;</opm>",
      "<!DOCTYPE opm [<!ENTITY % p SYSTEM \"http://example.com/p.dtd\"> %p;]>\n<opm/>",
      laughs,
  };
  for (const std::string& c : cases) {
    const std::string why = XmlRefusal(c);
    EXPECT_TRUE(Has(why, "x.xml:") && Has(why, "<!DOCTYPE> is not supported")) << c << "\n" << why;
    EXPECT_LT(why.size(), 200u) << why;
  }
  EXPECT_TRUE(Has(XmlRefusal(laughs), "x.xml:2: <!DOCTYPE>")) << XmlRefusal(laughs);
}

// An entity reference without a declaration is refused naming the element and the entity;
// the five predefined ones and character references are decoded.
TEST(XmlLite, OnlyThePredefinedEntitiesAndCharacterReferences) {
  const XmlElement e = ParseXml("<r a=\"&lt;&#x41;\">&amp;&gt;&quot;&apos;&#66;&#xe9;</r>", "e.xml");
  EXPECT_EQ(e.text, "&>\"'B\xc3\xa9");
  EXPECT_EQ(*e.Attribute("a"), "<A");
  const std::string unknown = XmlRefusal("<r>\n<s>&nbsp;</s></r>");
  EXPECT_TRUE(Has(unknown, "x.xml:2: <s> has the unknown entity &nbsp;")) << unknown;
  const std::string in_attribute = XmlRefusal("<r a=\"&x;\"/>");
  EXPECT_TRUE(Has(in_attribute, "x.xml:1:") && Has(in_attribute, "entity")) << in_attribute;
  EXPECT_TRUE(Has(XmlRefusal("<r>&#0;</r>"), "x.xml:1:"));
}

// Malformed documents: expat's finding, with the line and the construct.
TEST(XmlLite, MalformedDocumentsAreRefusedWithLineAndConstruct) {
  const struct {
    std::string text, expected;
  } cases[] = {
      {"", "x.xml:1: (document) has no root element"},
      {"  \n <!-- only a comment -->\n", "(document) has no root element"},
      {"<r>\n<s>", "x.xml:2: <s> is never closed"},
      {"<r></s>", "x.xml:1: </s> closes <r>"},
      {"<r a=1/>", "x.xml:1: <r>"},
      {"<r a='1' a='2'/>", "x.xml:1: <r> duplicate attribute"},
      {"<r/>\n<r/>", "x.xml:2: <r>"},
      {"<r/>\ntext", "x.xml:2: (document) has more content"},
      {"<r><![CDATA[open</r>", "x.xml:1: <![CDATA["},
      {"<r><!-- open </r>", "x.xml:1: <!-- comment"},
      {"<r>\x01</r>", "x.xml:1: <r>"},
      {std::string("<r>a\0b</r>", 10), "x.xml:1: <r>"},
      {"<r>\xff\xfe</r>", "x.xml:1: <r>"},
      {"<1r/>", "x.xml:1:"},
  };
  for (const auto& c : cases) {
    const std::string why = XmlRefusal(c.text);
    EXPECT_TRUE(Has(why, c.expected)) << "[" << c.text << "] " << why;
  }
}

// Depth, element count and size are bounded before the tree can grow with the input.
TEST(XmlLite, DepthElementsAndSizeAreBounded) {
  std::string ok_deep, too_deep;
  for (int k = 0; k < kMaxXmlDepth; ++k) ok_deep += "<a>";
  for (int k = 0; k < kMaxXmlDepth; ++k) ok_deep += "</a>";
  EXPECT_NO_THROW(ParseXml(ok_deep, "d.xml"));
  for (int k = 0; k < 100000; ++k) too_deep += "<a>\n";
  const std::string deep = XmlRefusal(too_deep);
  EXPECT_TRUE(Has(deep, "x.xml:33: <a> nests deeper than 32 levels")) << deep;
  std::string wide = "<r>";
  for (std::size_t k = 0; k < kMaxXmlElements; ++k) wide += "<e/>";
  wide += "</r>";
  const std::string many = XmlRefusal(wide);
  EXPECT_TRUE(Has(many, "<e> is one element more than the 10000")) << many;
  const std::string big = XmlRefusal("<r>" + std::string(kMaxXmlBytes, ' ') + "</r>");
  EXPECT_TRUE(Has(big, "x.xml: ") && Has(big, "larger than the 16777216 bytes")) << big.substr(0, 200);
}

}  // namespace
}  // namespace tiltops::sim
