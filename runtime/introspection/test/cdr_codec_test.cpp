// The CDR codec and the YAML rendering on hand-written types and byte strings.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <string>

#include "hyfcq/introspection/introspection.hpp"

namespace hyfcq::introspection {
namespace {

using Bytes = std::vector<std::uint8_t>;

const TypeRegistry& registry() {
  static const TypeRegistry r = [] {
    TypeRegistry reg;
    reg.add_idl(R"(
module t { module msg {
  struct Vec { double x; double y; };
  struct Rec {
    uint8 a;            // first
    double d;           // aligned to 8
    string name;        // a string
    sequence<Vec> vs;
    int16 arr[2];
    boolean flag;
  };
  struct Wide { uint32 u; uint64 w; };
  struct Flags { sequence<boolean> b; };
  struct Blob { sequence<octet> data; };
  struct Nest2 { uint8 v; };
  struct Nest { sequence<Nest2> n; };
  struct Nums { int8 i8; uint16 u16; int32 i32; uint64 u64; float f; char c; };
}; };
)",
                "t.idl");
    return reg;
  }();
  return r;
}

/// Rec{a=1, d=2.5, name="ab", vs=[{3,4}], arr=[-1, 2], flag=true} as Fast-CDR writes it.
Bytes rec_bytes() {
  return {
      0x00, 0x01, 0x00, 0x00,                        // CDR_LE
      0x01, 0,    0,    0,    0,   0,   0,    0,     // a, pad to 8
      0,    0,    0,    0,    0,   0,   0x04, 0x40,  // d = 2.5
      0x03, 0,    0,    0,    'a', 'b', 0,           // name: length 3 incl. NUL (offset 20)
      0,                                             // pad to 4
      0x01, 0,    0,    0,                           // vs: count 1 (offset 28)
      0,    0,    0,    0,                           // pad to 8
      0,    0,    0,    0,    0,   0,   0x08, 0x40,  // vs[0].x = 3 (offset 36)
      0,    0,    0,    0,    0,   0,   0x10, 0x40,  // vs[0].y = 4
      0xff, 0xff, 0x02, 0x00,                        // arr
      0x01,                                          // flag
  };
}

TEST(CdrCodec, DecodesHandWrittenLayout) {
  const Value v = decode(registry(), "t::msg::Rec", rec_bytes());
  EXPECT_EQ(v["a"].as_uint64(), 1u);
  EXPECT_EQ(v["d"].as_double(), 2.5);
  EXPECT_EQ(v["name"].as_string(), "ab");
  ASSERT_EQ(v["vs"].size(), 1u);
  EXPECT_EQ(v["vs"].at(0)["x"].as_double(), 3.0);
  EXPECT_EQ(v["vs"].at(0)["y"].as_double(), 4.0);
  EXPECT_EQ(v["arr"].at(0).as_int64(), -1);
  EXPECT_EQ(v["arr"].at(1).as_int64(), 2);
  EXPECT_TRUE(v["flag"].as_bool());
  EXPECT_EQ(encode(registry(), v), rec_bytes());
}

TEST(CdrCodec, DecodesBigEndianAndXcdr2) {
  // Wide{u=1, w=2}: XCDR1 aligns w to 8, XCDR2 to 4.
  const Bytes be = {0x00, 0x00, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2};
  const Value v = decode(registry(), "t::msg::Wide", be);
  EXPECT_EQ(v["u"].as_uint64(), 1u);
  EXPECT_EQ(v["w"].as_uint64(), 2u);
  const Bytes xcdr2 = {0x00, 0x07, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0};
  const Value v2 = decode(registry(), "t::msg::Wide", xcdr2);
  EXPECT_EQ(v2["w"].as_uint64(), 2u);
  // Re-encoded as XCDR1 little endian.
  const Bytes le = {0x00, 0x01, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(encode(registry(), v2), le);
}

TEST(CdrCodec, DecodesXcdr2DheaderBeforeCollectionsOfStructs) {
  const Bytes xcdr2 = {
      0x00, 0x07, 0x00, 0x00,          // CDR2_LE
      0x01, 0, 0, 0,                   // a, pad to 4
      0, 0, 0, 0, 0, 0, 0x04, 0x40,    // d (64-bit types aligned to 4)
      0x03, 0, 0, 0, 'a', 'b', 0, 0,   // name, pad
      20, 0, 0, 0,                     // DHEADER of vs: 20 bytes follow
      0x01, 0, 0, 0,                   // count
      0, 0, 0, 0, 0, 0, 0x08, 0x40,    // x
      0, 0, 0, 0, 0, 0, 0x10, 0x40,    // y
      0xff, 0xff, 0x02, 0x00, 0x01,    // arr, flag
  };
  const Value v = decode(registry(), "t::msg::Rec", xcdr2);
  EXPECT_EQ(encode(registry(), v), rec_bytes());
  Bytes bad = xcdr2;
  bad[24] = 24;  // DHEADER disagreeing with the content
  EXPECT_THROW(decode(registry(), "t::msg::Rec", bad), DecodeError);
}

TEST(CdrCodec, TruncationNamesTheFieldPath) {
  const Bytes full = rec_bytes();
  for (std::size_t len = 0; len < full.size(); ++len) {
    EXPECT_THROW(decode(registry(), "t::msg::Rec", full.data(), len), DecodeError) << len;
  }
  try {
    decode(registry(), "t::msg::Rec", full.data(), 40);
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_STREQ(e.what(), "payload truncated at Rec.vs[0].x (offset 36, payload size 40)");
  }
  try {
    decode(registry(), "t::msg::Rec", full.data(), 2);
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("shorter than the 4-byte encapsulation header"),
              std::string::npos);
  }
  EXPECT_THROW(decode(registry(), "t::msg::Rec", nullptr, 0), DecodeError);
}

TEST(CdrCodec, RejectsMalformedPayloads) {
  auto expect_error = [](const Bytes& b, const char* type, const std::string& needle) {
    try {
      decode(registry(), type, b);
      FAIL() << needle;
    } catch (const DecodeError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // Absurd sequence count: rejected before allocating anything.
  expect_error({0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 1, 2, 3}, "t::msg::Blob",
               "sequence length 4294967295 cannot fit in the remaining 3 bytes");
  expect_error({0, 1, 0, 0, 0x00, 0x00, 0x00, 0x10}, "t::msg::Nest",
               "at Nest.n (offset 4): sequence length 268435456");
  // Invalid boolean.
  expect_error({0, 1, 0, 0, 2, 0, 0, 0, 1, 7}, "t::msg::Flags",
               "at Flags.b[1] (offset 9): invalid boolean value 7");
  // String without its NUL, string longer than the payload.
  Bytes rec = rec_bytes();
  rec[26] = 'c';
  expect_error(rec, "t::msg::Rec", "at Rec.name (offset 20): string of length 3 is not NUL");
  rec = rec_bytes();
  rec[25] = 0;
  expect_error(rec, "t::msg::Rec", "string contains a NUL character at index 1");
  rec = rec_bytes();
  rec[23] = 0x7f;
  expect_error(rec, "t::msg::Rec", "string length 2130706435 exceeds the payload size");
  // Trailing garbage (a wrong type), unsupported encapsulation.
  rec = rec_bytes();
  rec.insert(rec.end(), {0, 0, 0, 0, 0, 0});
  expect_error(rec, "t::msg::Rec", "6 unexpected bytes after the end of t::msg::Rec");
  DecodeOptions lenient;
  lenient.allow_trailing_bytes = true;
  EXPECT_NO_THROW(decode(registry(), "t::msg::Rec", rec, lenient));
  rec.resize(rec_bytes().size() + 3);  // up to 3 bytes of padding are fine
  EXPECT_NO_THROW(decode(registry(), "t::msg::Rec", rec));
  expect_error({0, 3, 0, 0, 1}, "t::msg::Flags", "unsupported encapsulation 0x0003");
  // Unknown type.
  EXPECT_THROW(decode(registry(), "t::msg::Nope", rec_bytes()), UnknownTypeError);
}

TEST(CdrCodec, DepthLimit) {
  TypeRegistry r;
  r.add_idl(
      "struct L0 { uint8 v; }; struct L1 { L0 a; }; struct L2 { L1 a; }; "
      "struct L3 { L2 a; };");
  const Bytes b = {0, 1, 0, 0, 5};
  EXPECT_EQ(decode(r, "L3", b)["a"]["a"]["a"]["v"].as_uint64(), 5u);
  DecodeOptions shallow;
  shallow.max_depth = 2;
  EXPECT_THROW(decode(r, "L3", b, shallow), DecodeError);
}

TEST(CdrCodec, YamlErrorsNameTheField) {
  auto expect_error = [](const char* yaml, const std::string& needle) {
    try {
      encode(registry(), "t::msg::dds_::Rec_", YAML::Load(yaml));
      FAIL() << yaml;
    } catch (const EncodeError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("{a: 1, colour: red}",
               "Rec: unknown field 'colour' in t::msg::Rec (valid fields: a, d, name, vs, arr, "
               "flag)");
  expect_error("vs: [{x: 1, z: 2}]", "Rec.vs[0]: unknown field 'z' in t::msg::Vec");
  expect_error("d: abc", "Rec.d: expected a number (double), got 'abc'");
  expect_error("d: [1]", "Rec.d: expected a double value, got a list");
  expect_error("a: 256", "Rec.a: '256' is out of range for uint8 [0, 255]");
  expect_error("a: -1", "Rec.a: '-1' is out of range for uint8");
  expect_error("a: 1.5", "Rec.a: expected an integer (uint8), got '1.5'");
  expect_error("arr: [1, 40000]", "Rec.arr[1]: '40000' is out of range for int16 [-32768, 32767]");
  expect_error("arr: [1]", "Rec.arr: expected exactly 2 elements (int16[2]), got 1");
  expect_error("flag: maybe", "Rec.flag: expected a boolean (true/false), got 'maybe'");
  expect_error("vs: {x: 1}", "Rec.vs: expected a list (sequence<t::msg::Vec>), got a map");
  expect_error("name: {a: 1}", "Rec.name: expected a string, got a map");
  expect_error("[1, 2]", "Rec: expected a map of the fields of t::msg::Rec, got a list");
  expect_error("d: 1e999", "Rec.d: '1e999' is out of range for double");
  try {
    encode(registry(), "t::msg::Nums", YAML::Load("f: 1e39"));
    FAIL();
  } catch (const EncodeError& e) {
    EXPECT_STREQ(e.what(), "Nums.f: '1e39' is out of range for float");
  }
}

TEST(CdrCodec, YamlNumbersAndDefaults) {
  const Value v = from_yaml(registry(), "t::msg::Nums", YAML::Load(R"(
i8: -128
u16: 0xFFFF
i32: -2147483648
u64: 18446744073709551615
f: 0.1
c: A
)"));
  EXPECT_EQ(v["i8"].as_int64(), -128);
  EXPECT_EQ(v["u16"].as_uint64(), 65535u);
  EXPECT_EQ(v["i32"].as_int64(), -2147483648LL);
  EXPECT_EQ(v["u64"].as_uint64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(v["f"].as_double(), static_cast<double>(0.1f));  // rounded to float
  EXPECT_EQ(v["c"].as_int64(), 'A');
  EXPECT_EQ(from_yaml(registry(), "t::msg::Nums", YAML::Load("c: 66"))["c"].as_int64(), 66);
  // Null or missing: all defaults.
  const Bytes defaults = encode(registry(), "t::msg::Rec", YAML::Node());
  EXPECT_EQ(defaults, encode(registry(), default_value(registry(), "t::msg::Rec")));
  EXPECT_EQ(defaults, encode(registry(), "t::msg::Rec", YAML::Load("{}")));
  const Value d = decode(registry(), "t::msg::Rec", defaults);
  EXPECT_EQ(d["name"].as_string(), "");
  EXPECT_EQ(d["vs"].size(), 0u);
  EXPECT_EQ(d["arr"].size(), 2u);
  EXPECT_FALSE(d["flag"].as_bool());
}

TEST(CdrCodec, EncodeChecksTheValueShape) {
  Value v = default_value(registry(), "t::msg::Vec");
  EXPECT_NO_THROW(encode(registry(), v));
  Value wrong = Value::structure("t::msg::Vec");
  wrong.add_field("x", Value::floating(Primitive::kFloat64, 1.0));
  wrong.add_field("y", Value::floating(Primitive::kFloat32, 1.0));
  try {
    encode(registry(), wrong);
    FAIL();
  } catch (const EncodeError& e) {
    EXPECT_STREQ(e.what(), "Vec.y: expected double, got float");
  }
  Value renamed = Value::structure("t::msg::Vec");
  renamed.add_field("x", Value::floating(Primitive::kFloat64, 1.0));
  renamed.add_field("z", Value::floating(Primitive::kFloat64, 1.0));
  EXPECT_THROW(encode(registry(), renamed), EncodeError);
  EXPECT_THROW(encode(registry(), Value::string("x")), EncodeError);
}

TEST(YamlFormat, EchoStyleText) {
  const Value v = decode(registry(), "t::msg::Rec", rec_bytes());
  EXPECT_EQ(to_yaml(v),
            "a: 1\n"
            "d: 2.5\n"
            "name: \"ab\"\n"
            "vs:\n"
            "  - x: 3.0\n"
            "    y: 4.0\n"
            "arr: [-1, 2]\n"
            "flag: true\n");
  // Parses back to the same sample.
  EXPECT_EQ(encode(registry(), "t::msg::Rec", YAML::Load(to_yaml(v))), rec_bytes());
  // Via a YAML::Node as well.
  EXPECT_EQ(encode(registry(), "t::msg::Rec", to_yaml_node(v)), rec_bytes());
}

TEST(YamlFormat, ScalarsAndTruncation) {
  Scalar s{};
  s.d = 0.1;
  EXPECT_EQ(format_scalar(Primitive::kFloat64, s), "0.1");
  s.d = static_cast<float>(0.1);
  EXPECT_EQ(format_scalar(Primitive::kFloat32, s), "0.1");
  s.d = 1e300;
  EXPECT_EQ(format_scalar(Primitive::kFloat64, s), "1e+300");
  s.d = -3.0;
  EXPECT_EQ(format_scalar(Primitive::kFloat64, s), "-3.0");
  s.d = std::nan("");
  EXPECT_EQ(format_scalar(Primitive::kFloat64, s), ".nan");
  s.d = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(format_scalar(Primitive::kFloat32, s), "-.inf");
  s.i = -5;
  EXPECT_EQ(format_scalar(Primitive::kInt32, s), "-5");
  Bytes blob = {0, 1, 0, 0, 5, 0, 0, 0, 1, 2, 3, 4, 5};
  const Value b = decode(registry(), "t::msg::Blob", blob);
  YamlOptions opt;
  opt.max_list_elements = 2;
  EXPECT_EQ(to_yaml(b, opt), "data: [1, 2]  # ... 3 more elements\n");
  EXPECT_EQ(to_yaml(b), "data: [1, 2, 3, 4, 5]\n");
}

/// Collapses runs of spaces (describe() aligns its comments).
std::string squeeze(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == ' ' && !out.empty() && out.back() == ' ') continue;
    out += c;
  }
  return out;
}

TEST(YamlFormat, DescribeAndFieldNames) {
  EXPECT_EQ(field_names(registry(), "t::msg::Rec"),
            (std::vector<std::string>{"a", "d", "name", "vs", "arr", "flag"}));
  TypeRegistry r;
  r.add_idl("module m { struct V { double x; double y; }; struct S { V v; uint8 a; }; };");
  EXPECT_EQ(field_paths(r, "m::S"), (std::vector<std::string>{"v.x", "v.y", "a"}));
  const std::string text = describe(registry(), "t::msg::Rec");
  EXPECT_EQ(squeeze(text),
            "# t::msg::Rec (DDS type t::msg::dds_::Rec_)\n"
            "a: 0 # uint8: first\n"
            "d: 0.0 # double: aligned to 8\n"
            "name: \"\" # string: a string\n"
            "vs: [] # sequence<t::msg::Vec>\n"
            "# each element: {x: 0.0, y: 0.0}\n"
            "arr: [0, 0] # int16[2]\n"
            "flag: false # boolean\n")
      << text;
  // Comments start in one column.
  EXPECT_NE(text.find("\na: 0" + std::string(36, ' ') + "# uint8: first\n"), std::string::npos)
      << text;
  // The skeleton is valid input.
  EXPECT_NO_THROW(encode(registry(), "t::msg::Rec", YAML::Load(text)));
}

}  // namespace
}  // namespace hyfcq::introspection
