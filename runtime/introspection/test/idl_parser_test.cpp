// The IDL subset parser and the TypeRegistry.
#include <gtest/gtest.h>

#include <string>

#include "hyfcq/introspection/introspection.hpp"

namespace hyfcq::introspection {
namespace {

/// Expects add_idl to throw an IdlError whose message contains `needle` and names `line`.
void expect_idl_error(const std::string& text, int line, const std::string& needle) {
  TypeRegistry r;
  try {
    r.add_idl(text, "t.idl");
    FAIL() << "no error for:\n" << text;
  } catch (const IdlError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t.idl:" + std::to_string(line) + ":"), std::string::npos)
        << e.what();
  }
}

TEST(IdlParser, DdsNameMapping) {
  EXPECT_EQ(to_dds_type_name("hyfcq_msgs::msg::Odometry"), "hyfcq_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(to_dds_type_name("T"), "dds_::T_");
  EXPECT_EQ(from_dds_type_name("hyfcq_msgs::msg::dds_::Odometry_"), "hyfcq_msgs::msg::Odometry");
  EXPECT_EQ(from_dds_type_name("dds_::T_"), "T");
  EXPECT_EQ(from_dds_type_name("hyfcq_msgs::msg::Odometry"), std::nullopt);
  EXPECT_EQ(from_dds_type_name("a::xdds_::T_"), std::nullopt);
  EXPECT_EQ(from_dds_type_name("a::dds_::_"), std::nullopt);
}

TEST(IdlParser, SpellingsCommentsAndPreprocessor) {
  TypeRegistry r;
  r.add_idl(R"(
#ifndef X
#define X \
  continued
/* block
   comment */ module a { // trailing on module line
  module b {
    struct S {
      short s; unsigned short us;   // two on one line
      long l; unsigned long ul;
      long long ll; unsigned long long ull;
      boolean b; octet o; char c; int8 i8; uint8 u8;
      float f; double d; string str; string<5> bs;
      sequence<sequence<float> > ss;
      sequence<string, 3> names;
      double m[2][3], v[4];
    };
  };
};
#endif
)",
            "spell.idl");
  const StructDef& s = r.at("a::b::S");
  auto type = [&](const char* n) { return s.find_field(n)->type.to_string(); };
  EXPECT_EQ(type("s"), "int16");
  EXPECT_EQ(type("us"), "uint16");
  EXPECT_EQ(type("l"), "int32");
  EXPECT_EQ(type("ul"), "uint32");
  EXPECT_EQ(type("ll"), "int64");
  EXPECT_EQ(type("ull"), "uint64");
  EXPECT_EQ(type("b"), "boolean");
  EXPECT_EQ(type("o"), "octet");
  EXPECT_EQ(type("c"), "char");
  EXPECT_EQ(type("i8"), "int8");
  EXPECT_EQ(type("u8"), "uint8");
  EXPECT_EQ(type("f"), "float");
  EXPECT_EQ(type("d"), "double");
  EXPECT_EQ(type("str"), "string");
  EXPECT_EQ(type("bs"), "string<5>");
  EXPECT_EQ(type("ss"), "sequence<sequence<float>>");
  EXPECT_EQ(type("names"), "sequence<string, 3>");
  EXPECT_EQ(type("m"), "double[2][3]");
  EXPECT_EQ(type("v"), "double[4]");
  EXPECT_EQ(s.find_field("us")->comment, "two on one line");
  EXPECT_EQ(s.find_field("s")->comment, "two on one line");
  EXPECT_EQ(s.find_field("l")->comment, "");
  EXPECT_EQ(s.line, 8);
  EXPECT_EQ(s.find_field("ll")->line, 11);
}

TEST(IdlParser, ReferencesResolveInEnclosingModulesFirst) {
  TypeRegistry r;
  r.add_idl(R"(
module a {
  struct V { double outer; };
  module b {
    struct V { int32 inner; };
    struct UsesInner { V v; };
    struct UsesOuter { a::V v; ::a::V w; };
  };
  module c {
    struct UsesOuter { V v; b::V bv; sequence<V> vs; V arr[2]; };
  };
};
struct Top { a::b::V v; };
)");
  EXPECT_EQ(r.at("a::b::UsesInner").fields[0].type.struct_name, "a::b::V");
  EXPECT_EQ(r.at("a::b::UsesOuter").fields[0].type.struct_name, "a::V");
  EXPECT_EQ(r.at("a::b::UsesOuter").fields[1].type.struct_name, "a::V");
  const StructDef& c = r.at("a::c::UsesOuter");
  EXPECT_EQ(c.fields[0].type.struct_name, "a::V");
  EXPECT_EQ(c.fields[1].type.struct_name, "a::b::V");
  EXPECT_EQ(c.fields[2].type.to_string(), "sequence<a::V>");
  EXPECT_EQ(c.fields[3].type.to_string(), "a::V[2]");
  EXPECT_EQ(r.at("Top").fields[0].type.struct_name, "a::b::V");
}

TEST(IdlParser, ReferencesAcrossTexts) {
  TypeRegistry r;
  r.add_idl("module m { struct P { double x; }; const uint32 N = 3; typedef float F3[N]; };");
  r.add_idl("module m { module n { struct Q { P p; F3 f; double d[N * 2 - 1]; }; }; };");
  const StructDef& q = r.at("m::n::Q");
  EXPECT_EQ(q.fields[0].type.struct_name, "m::P");
  EXPECT_EQ(q.fields[1].type.to_string(), "float[3]");
  EXPECT_EQ(q.fields[2].type.to_string(), "double[5]");
  EXPECT_EQ(r.find_constant("m::N"), 3);
  ASSERT_NE(r.find_typedef("m::F3"), nullptr);
}

TEST(IdlParser, AnnotationsSkippedUnlessLayoutChanging) {
  TypeRegistry r;
  r.add_idl(R"(module m { @final @topic struct S { @key uint32 id; @default(5) double v; };
                          @appendable struct T { @unit("m") double x; }; };)");
  EXPECT_EQ(r.at("m::S").fields.size(), 2u);
  expect_idl_error("module m {\n@mutable struct S { uint32 id; };\n};", 2, "@mutable");
  expect_idl_error("struct S {\n  @optional double v;\n};", 2, "@optional");
}

TEST(IdlParser, IdenticalDuplicatesAcceptedConflictsRejected) {
  TypeRegistry r;
  const std::string common = "module m { struct V { double x; double y; }; };";
  r.add_idl(common, "a.idl");
  r.add_idl(common + " module m { struct W { V v; }; };", "b.idl");
  EXPECT_EQ(r.size(), 2u);
  try {
    r.add_idl("module m {\n struct V { double x; float y; };\n struct Z { double z; }; };",
              "c.idl");
    FAIL();
  } catch (const IdlError& e) {
    EXPECT_NE(std::string(e.what()).find("conflicting redefinition of struct m::V"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_FALSE(r.contains("m::Z"));  // atomic: nothing of the failing text was added
  expect_idl_error("struct A { double x; };\nstruct A { int32 x; };", 2, "conflicting");
  // Constants and typedefs too (found by fuzz_idl_parser: the second value was silently
  // dropped by the registry while later structs of the same text had used it).
  expect_idl_error("const uint32 N = 4;\nconst uint32 N = 2;", 2,
                   "conflicting redefinition of constant N");
  expect_idl_error("typedef double T;\ntypedef float T;", 2, "conflicting redefinition of typedef T");
  r.add_idl("const uint32 K = 3; const uint32 K = 3; typedef double D; typedef double D;", "d.idl");
  EXPECT_EQ(r.find_constant("K"), 3);
}

TEST(IdlParser, ErrorsNameTheLine) {
  expect_idl_error("module m {\n  struct S {\n    Vector3 p;\n  };\n};", 3,
                   "unknown type 'Vector3' in module m");
  expect_idl_error("struct S {\n  double x\n};", 3, "expected ';' after a member declaration");
  expect_idl_error("module m {\n  enum Color { RED };\n};", 2, "unsupported IDL construct 'enum'");
  expect_idl_error("struct S {\n  double x;\n  double x;\n};", 3, "duplicate member 'x'");
  expect_idl_error("struct S {\n  double a[0];\n};", 2, "array length must be a positive");
  expect_idl_error("module m {\n  struct S { double x; };\n", 3, "missing '}' closing module");
  expect_idl_error("struct S { double x; };\n/* never closed", 2, "unterminated /* comment");
  expect_idl_error("\n\nstruct S { unsigned char c; };", 3, "expected 'short' or 'long'");
  expect_idl_error("struct S { long double d; };", 1, "'long double' is not supported");
  expect_idl_error("struct S { wstring w; };", 1, "unsupported IDL construct 'wstring'");
  expect_idl_error("struct S { double a[M]; };", 1, "unknown integer constant 'M'");
  expect_idl_error("struct S : Base { double a; };", 1, "inheritance");
  expect_idl_error("struct S { double a; } $", 1, "unexpected character '$'");
  // Constant expressions outside int64 are errors, not undefined behaviour.
  expect_idl_error("const int64 A = 9223372036854775807 + 1;", 1, "overflows int64");
  expect_idl_error("const int64 A = 4611686018427387904 * 2;", 1, "overflows int64");
  expect_idl_error("const int64 A = -9223372036854775807 - 2;", 1, "overflows int64");
  expect_idl_error("const int64 A = (-9223372036854775807 - 1) / -1;", 1, "overflows int64");
  expect_idl_error("const int64 A = -(-9223372036854775807 - 1);", 1, "overflows int64");
}

TEST(IdlParser, ForwardDeclarationsAndEmptyInput) {
  TypeRegistry r;
  r.add_idl("");
  r.add_idl("// only a comment\n#pragma once\n");
  r.add_idl("module m { struct S; struct S { double x; }; };");
  EXPECT_EQ(r.size(), 1u);
}

}  // namespace
}  // namespace hyfcq::introspection
