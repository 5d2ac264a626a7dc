#include "idl_parser.hpp"

#include <cctype>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace hyfcq::introspection::detail {
namespace {

/// Keywords of IDL constructs this parser does not support (clear error instead of confusion).
const std::set<std::string, std::less<>>& unsupported_keywords() {
  static const std::set<std::string, std::less<>> words = {
      "union", "enum",      "bitmask",   "bitset",    "map",    "wstring",  "wchar", "fixed",
      "any",   "interface", "valuetype", "exception", "native", "abstract", "local", "component",
      "home",  "eventtype", "porttype",  "connector", "Object", "ValueBase"};
  return words;
}

struct Token {
  enum class Kind { kIdent, kNumber, kString, kChar, kPunct, kEnd };
  Kind kind{Kind::kEnd};
  std::string text;
  int line{0};
  int column{0};
};

/// Splits IDL text into tokens; skips comments and preprocessor lines, remembering trailing
/// `//` comments (those after a token on the same line) by line.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    while (true) {
      skip_space_and_comments(tokens);
      Token t;
      t.line = line_;
      t.column = column();
      if (pos_ >= text_.size()) {
        t.kind = Token::Kind::kEnd;
        tokens.push_back(t);
        return tokens;
      }
      const char c = text_[pos_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        const std::size_t start = pos_;
        while (pos_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
          ++pos_;
        }
        t.kind = Token::Kind::kIdent;
        t.text = std::string(text_.substr(start, pos_ - start));
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && pos_ + 1 < text_.size() &&
                  std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])))) {
        const std::size_t start = pos_;
        while (pos_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.' ||
                ((text_[pos_] == '+' || text_[pos_] == '-') &&
                 (text_[pos_ - 1] == 'e' || text_[pos_ - 1] == 'E')))) {
          ++pos_;
        }
        t.kind = Token::Kind::kNumber;
        t.text = std::string(text_.substr(start, pos_ - start));
      } else if (c == '"' || c == '\'') {
        t.kind = c == '"' ? Token::Kind::kString : Token::Kind::kChar;
        ++pos_;
        while (pos_ < text_.size() && text_[pos_] != c) {
          if (text_[pos_] == '\\' && pos_ + 1 < text_.size()) ++pos_;
          if (text_[pos_] == '\n') fail(t, "unterminated literal");
          t.text.push_back(text_[pos_]);
          ++pos_;
        }
        if (pos_ >= text_.size()) fail(t, "unterminated literal");
        ++pos_;
      } else if (c == ':' && pos_ + 1 < text_.size() && text_[pos_ + 1] == ':') {
        t.kind = Token::Kind::kPunct;
        t.text = "::";
        pos_ += 2;
      } else if (std::string_view("{}();,<>[]=@:+-*/%()|&^~").find(c) != std::string_view::npos) {
        t.kind = Token::Kind::kPunct;
        t.text = std::string(1, c);
        ++pos_;
      } else {
        fail(t, std::string("unexpected character '") + c + "'");
      }
      tokens.push_back(std::move(t));
    }
  }

  std::map<int, std::string> take_trailing_comments() { return std::move(trailing_comments_); }

 private:
  int column() const { return static_cast<int>(pos_ - line_start_) + 1; }

  [[noreturn]] void fail(const Token& t, const std::string& message) const {
    throw IdlError(source_, t.line, t.column, message);
  }

  void newline() {
    ++line_;
    line_start_ = pos_ + 1;
  }

  bool at_line_start() const {
    for (std::size_t i = line_start_; i < pos_; ++i) {
      if (!std::isspace(static_cast<unsigned char>(text_[i]))) return false;
    }
    return true;
  }

  void skip_space_and_comments(const std::vector<Token>& tokens) {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        newline();
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '#' && at_line_start()) {
        // Preprocessor directive: skip to the end of the line, honouring '\' continuations.
        while (pos_ < text_.size() && text_[pos_] != '\n') {
          if (text_[pos_] == '\\' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') {
            ++pos_;
            newline();
          }
          ++pos_;
        }
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
        const std::size_t start = pos_ + 2;
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        if (!tokens.empty() && tokens.back().line == line_) {
          std::string comment(text_.substr(start, pos_ - start));
          const auto first = comment.find_first_not_of(" \t/");
          const auto last = comment.find_last_not_of(" \t\r");
          comment = first == std::string::npos ? "" : comment.substr(first, last - first + 1);
          trailing_comments_[line_] = comment;
        }
      } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
        Token t;
        t.line = line_;
        t.column = column();
        pos_ += 2;
        while (pos_ + 1 < text_.size() && !(text_[pos_] == '*' && text_[pos_ + 1] == '/')) {
          if (text_[pos_] == '\n') newline();
          ++pos_;
        }
        if (pos_ + 1 >= text_.size()) fail(t, "unterminated /* comment");
        pos_ += 2;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_{0};
  std::size_t line_start_{0};
  int line_{1};
  std::map<int, std::string> trailing_comments_;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& source, const TypeRegistry& existing)
      : source_(source), existing_(existing) {
    Lexer lexer(text, source);
    tokens_ = lexer.run();
    comments_ = lexer.take_trailing_comments();
  }

  ParsedIdl run() {
    parse_definitions(/*in_module=*/false);
    return std::move(result_);
  }

 private:
  // ---- token helpers ---------------------------------------------------------------------
  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t i = std::min(index_ + ahead, tokens_.size() - 1);
    return tokens_[i];
  }
  const Token& next() {
    const Token& t = tokens_[index_];
    if (index_ + 1 < tokens_.size()) ++index_;
    return t;
  }
  bool is_punct(const char* p, std::size_t ahead = 0) const {
    return peek(ahead).kind == Token::Kind::kPunct && peek(ahead).text == p;
  }
  bool is_ident(const char* word, std::size_t ahead = 0) const {
    return peek(ahead).kind == Token::Kind::kIdent && peek(ahead).text == word;
  }
  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Token::Kind::kEnd:
        return "end of input";
      case Token::Kind::kString:
        return "string literal";
      case Token::Kind::kChar:
        return "character literal";
      default:
        return "'" + t.text + "'";
    }
  }
  [[noreturn]] void fail(const Token& t, const std::string& message) const {
    throw IdlError(source_, t.line, t.column, message);
  }
  void expect_punct(const char* p, const char* context) {
    if (!is_punct(p)) {
      fail(peek(), std::string("expected '") + p + "' " + context + ", found " + describe(peek()));
    }
    next();
  }
  std::string expect_identifier(const char* what) {
    const Token& t = peek();
    if (t.kind != Token::Kind::kIdent) {
      fail(t, std::string("expected ") + what + ", found " + describe(t));
    }
    check_supported(t);
    next();
    return t.text;
  }
  void check_supported(const Token& t) const {
    if (t.kind == Token::Kind::kIdent && unsupported_keywords().count(t.text) != 0) {
      fail(t,
           "unsupported IDL construct '" + t.text +
               "' (the introspection subset has "
               "structs, typedefs, integer constants, primitives, strings, sequences and arrays)");
    }
  }

  std::string scoped(const std::string& name) const {
    std::string out;
    for (const auto& s : scope_) out += s + "::";
    return out + name;
  }

  // ---- definitions -----------------------------------------------------------------------
  void parse_definitions(bool in_module) {
    while (true) {
      const Token& t = peek();
      if (t.kind == Token::Kind::kEnd) {
        if (in_module) fail(t, "missing '}' closing module '" + scope_.back() + "'");
        return;
      }
      if (is_punct("}")) {
        if (!in_module) fail(t, "unexpected '}'");
        return;
      }
      if (is_punct(";")) {
        next();
        continue;
      }
      const bool skip_extensibility = parse_annotations();
      (void)skip_extensibility;
      const Token& kw = peek();
      if (is_ident("module")) {
        parse_module();
      } else if (is_ident("struct")) {
        parse_struct(kw);
      } else if (is_ident("typedef")) {
        parse_typedef();
      } else if (is_ident("const")) {
        parse_const();
      } else {
        check_supported(kw);
        fail(kw, "expected 'module', 'struct', 'typedef' or 'const', found " + describe(kw));
      }
    }
  }

  /// Skips annotations; rejects the ones that change the encoding. Returns true if any.
  bool parse_annotations() {
    bool any = false;
    while (is_punct("@")) {
      any = true;
      const Token& at = next();
      std::string name = expect_identifier("annotation name");
      while (is_punct("::")) {
        next();
        name = expect_identifier("annotation name");
      }
      if (name == "mutable" || name == "optional") {
        fail(at, "@" + name + " changes the CDR layout and is not supported");
      }
      if (name == "extensibility" && is_punct("(") && peek(1).kind == Token::Kind::kIdent &&
          peek(1).text == "MUTABLE") {
        fail(at, "@extensibility(MUTABLE) changes the CDR layout and is not supported");
      }
      if (is_punct("(")) {
        int depth = 0;
        do {
          if (peek().kind == Token::Kind::kEnd) fail(at, "unterminated annotation");
          if (is_punct("(")) ++depth;
          if (is_punct(")")) --depth;
          next();
        } while (depth > 0);
      }
    }
    return any;
  }

  void parse_module() {
    next();  // module
    const std::string name = expect_identifier("module name");
    expect_punct("{", "after the module name");
    scope_.push_back(name);
    parse_definitions(/*in_module=*/true);
    scope_.pop_back();
    expect_punct("}", "closing the module");
    expect_punct(";", "after the module's '}'");
  }

  void parse_struct(const Token& keyword) {
    next();  // struct
    const Token& name_token = peek();
    const std::string name = expect_identifier("struct name");
    if (is_punct(";")) {  // forward declaration
      next();
      return;
    }
    if (is_punct(":")) fail(peek(), "struct inheritance is not supported");
    expect_punct("{", "after the struct name");
    StructDef def;
    def.name = scoped(name);
    def.source = source_;
    def.line = keyword.line;
    std::set<std::string> member_names;
    while (!is_punct("}")) {
      if (peek().kind == Token::Kind::kEnd) fail(name_token, "missing '}' closing struct " + name);
      parse_annotations();
      const int member_line = peek().line;
      const TypeSpec base = parse_type();
      while (true) {
        const Token& member_token = peek();
        const std::string member = expect_identifier("member name");
        if (!member_names.insert(member).second) {
          fail(member_token, "duplicate member '" + member + "' in struct " + name);
        }
        Field field;
        field.name = member;
        field.type = parse_array_dims(base);
        field.line = member_line;
        def.fields.push_back(std::move(field));
        if (is_punct(",")) {
          next();
          continue;
        }
        break;
      }
      const int end_line = peek().line;
      expect_punct(";", "after a member declaration");
      auto comment = comments_.find(end_line);
      if (comment != comments_.end()) {
        for (auto it = def.fields.rbegin(); it != def.fields.rend() && it->line == member_line;
             ++it) {
          it->comment = comment->second;
        }
      }
    }
    next();  // }
    expect_punct(";", "after the struct's '}'");
    for (const auto& existing : result_.structs) {
      if (existing.name == def.name && !same_definition(existing, def)) {
        fail(keyword, "conflicting redefinition of struct " + def.name +
                          " (first defined at line " + std::to_string(existing.line) + ")");
      }
    }
    local_structs_.insert(def.name);
    result_.structs.push_back(std::move(def));
  }

  void parse_typedef() {
    next();  // typedef
    const TypeSpec base = parse_type();
    while (true) {
      const Token& name_token = peek();
      const std::string name = expect_identifier("typedef name");
      TypeSpec type = parse_array_dims(base);
      const std::string full = scoped(name);
      if (auto it = local_typedefs_.find(full); it != local_typedefs_.end() && it->second != type) {
        fail(name_token, "conflicting redefinition of typedef " + full);
      }
      local_typedefs_[full] = type;
      result_.typedefs.emplace_back(full, std::move(type));
      if (is_punct(",")) {
        next();
        continue;
      }
      break;
    }
    expect_punct(";", "after a typedef");
  }

  void parse_const() {
    const Token& keyword = next();  // const
    const TypeSpec type = parse_type();
    const Token& name_token = peek();
    const std::string name = expect_identifier("constant name");
    expect_punct("=", "after the constant name");
    const bool integral =
        type.kind == TypeSpec::Kind::kPrimitive &&
        (is_signed_integer(type.primitive) || is_unsigned_integer(type.primitive));
    if (integral) {
      const std::int64_t v = parse_const_expr();
      if (auto it = local_constants_.find(scoped(name));
          it != local_constants_.end() && it->second != v) {
        fail(name_token, "conflicting redefinition of constant " + scoped(name));
      }
      local_constants_[scoped(name)] = v;
      result_.constants.emplace_back(scoped(name), v);
    } else {
      // Non-integer constants are not needed for layouts: skip the expression.
      while (!is_punct(";")) {
        if (peek().kind == Token::Kind::kEnd) fail(keyword, "missing ';' after constant");
        next();
      }
    }
    expect_punct(";", "after a constant");
  }

  // ---- types -----------------------------------------------------------------------------
  TypeSpec parse_type() {
    const Token& t = peek();
    if (t.kind == Token::Kind::kPunct && t.text == "::") return resolve_reference();
    if (t.kind != Token::Kind::kIdent) fail(t, "expected a type, found " + describe(t));
    check_supported(t);
    static const std::map<std::string, Primitive, std::less<>> simple = {
        {"boolean", Primitive::kBool},   {"octet", Primitive::kOctet},
        {"char", Primitive::kChar},      {"int8", Primitive::kInt8},
        {"uint8", Primitive::kUint8},    {"int16", Primitive::kInt16},
        {"uint16", Primitive::kUint16},  {"int32", Primitive::kInt32},
        {"uint32", Primitive::kUint32},  {"int64", Primitive::kInt64},
        {"uint64", Primitive::kUint64},  {"float", Primitive::kFloat32},
        {"double", Primitive::kFloat64}, {"short", Primitive::kInt16},
    };
    if (auto it = simple.find(t.text); it != simple.end()) {
      next();
      return TypeSpec::make_primitive(it->second);
    }
    if (t.text == "long") {
      next();
      if (is_ident("long")) {
        next();
        return TypeSpec::make_primitive(Primitive::kInt64);
      }
      if (is_ident("double")) fail(t, "'long double' is not supported");
      return TypeSpec::make_primitive(Primitive::kInt32);
    }
    if (t.text == "unsigned") {
      next();
      if (is_ident("short")) {
        next();
        return TypeSpec::make_primitive(Primitive::kUint16);
      }
      if (is_ident("long")) {
        next();
        if (is_ident("long")) {
          next();
          return TypeSpec::make_primitive(Primitive::kUint64);
        }
        return TypeSpec::make_primitive(Primitive::kUint32);
      }
      fail(peek(), "expected 'short' or 'long' after 'unsigned', found " + describe(peek()));
    }
    if (t.text == "string") {
      next();
      std::uint32_t bound = 0;
      if (is_punct("<")) {
        next();
        bound = parse_bound("string bound");
        expect_punct(">", "closing the string bound");
      }
      return TypeSpec::make_string(bound);
    }
    if (t.text == "sequence") {
      next();
      expect_punct("<", "after 'sequence'");
      TypeSpec element = parse_type();
      std::uint32_t bound = 0;
      if (is_punct(",")) {
        next();
        bound = parse_bound("sequence bound");
      }
      expect_punct(">", "closing the sequence");
      return TypeSpec::make_sequence(std::move(element), bound);
    }
    return resolve_reference();
  }

  TypeSpec parse_array_dims(const TypeSpec& base) {
    std::vector<std::uint32_t> dims;
    while (is_punct("[")) {
      next();
      dims.push_back(parse_bound("array length"));
      expect_punct("]", "closing the array length");
    }
    TypeSpec type = base;
    for (auto it = dims.rbegin(); it != dims.rend(); ++it) {
      type = TypeSpec::make_array(std::move(type), *it);
    }
    return type;
  }

  /// Reads a (possibly scoped) name as written.
  std::string parse_scoped_name(bool& absolute) {
    absolute = false;
    std::string name;
    if (is_punct("::")) {
      next();
      absolute = true;
    }
    name = expect_identifier("a name");
    while (is_punct("::")) {
      next();
      name += "::" + expect_identifier("a name after '::'");
    }
    return name;
  }

  /// Candidate scoped names for a reference, innermost enclosing module first.
  std::vector<std::string> candidates(const std::string& name, bool absolute) const {
    std::vector<std::string> out;
    if (!absolute) {
      for (std::size_t depth = scope_.size(); depth > 0; --depth) {
        std::string prefix;
        for (std::size_t i = 0; i < depth; ++i) prefix += scope_[i] + "::";
        out.push_back(prefix + name);
      }
    }
    out.push_back(name);
    return out;
  }

  TypeSpec resolve_reference() {
    const Token& t = peek();
    bool absolute = false;
    const std::string name = parse_scoped_name(absolute);
    for (const auto& candidate : candidates(name, absolute)) {
      if (local_structs_.count(candidate) != 0) return TypeSpec::make_struct(candidate);
      if (auto it = local_typedefs_.find(candidate); it != local_typedefs_.end()) {
        return it->second;
      }
      if (existing_.find(candidate) != nullptr) {
        return TypeSpec::make_struct(candidate);
      }
      if (const TypeSpec* td = existing_.find_typedef(candidate)) return *td;
    }
    fail(t, "unknown type '" + name + "'" +
                (scope_.empty() ? std::string()
                                : " in module " + scoped("").substr(0, scoped("").size() - 2)) +
                " (types must be declared before use)");
  }

  // ---- constant expressions --------------------------------------------------------------
  std::uint32_t parse_bound(const char* what) {
    const Token& t = peek();
    const std::int64_t v = parse_const_expr();
    if (v <= 0 || v > std::numeric_limits<std::uint32_t>::max()) {
      fail(t, std::string(what) + " must be a positive 32-bit integer, got " + std::to_string(v));
    }
    return static_cast<std::uint32_t>(v);
  }

  std::int64_t parse_const_expr() {
    std::int64_t v = parse_term();
    while (is_punct("+") || is_punct("-")) {
      const Token& op = next();
      const std::int64_t rhs = parse_term();
      const bool overflow = op.text == "+" ? __builtin_add_overflow(v, rhs, &v)
                                           : __builtin_sub_overflow(v, rhs, &v);
      if (overflow) fail(op, "constant expression overflows int64");
    }
    return v;
  }

  std::int64_t parse_term() {
    std::int64_t v = parse_unary();
    while (is_punct("*") || is_punct("/") || is_punct("%")) {
      const Token& op = next();
      const std::int64_t rhs = parse_unary();
      if (op.text == "*") {
        if (__builtin_mul_overflow(v, rhs, &v)) fail(op, "constant expression overflows int64");
      } else {
        if (rhs == 0) fail(op, "division by zero in a constant expression");
        if (rhs == -1 && v == std::numeric_limits<std::int64_t>::min()) {
          fail(op, "constant expression overflows int64");
        }
        v = op.text == "/" ? v / rhs : v % rhs;
      }
    }
    return v;
  }

  std::int64_t parse_unary() {
    if (is_punct("-")) {
      const Token& op = next();
      const std::int64_t v = parse_unary();
      if (v == std::numeric_limits<std::int64_t>::min()) {
        fail(op, "constant expression overflows int64");
      }
      return -v;
    }
    if (is_punct("+")) {
      next();
      return parse_unary();
    }
    if (is_punct("(")) {
      next();
      const std::int64_t v = parse_const_expr();
      expect_punct(")", "in a constant expression");
      return v;
    }
    const Token& t = peek();
    if (t.kind == Token::Kind::kNumber) {
      next();
      std::string digits = t.text;
      int base = 10;
      if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
        base = 16;
        digits = digits.substr(2);
      } else if (digits.size() > 1 && digits[0] == '0') {
        base = 8;
        digits = digits.substr(1);
      }
      std::int64_t v = 0;
      for (char c : digits) {
        int d = -1;
        if (std::isdigit(static_cast<unsigned char>(c))) d = c - '0';
        if (base == 16 && std::isxdigit(static_cast<unsigned char>(c)) && d < 0) {
          d = std::tolower(static_cast<unsigned char>(c)) - 'a' + 10;
        }
        if (d < 0 || d >= base) fail(t, "expected an integer literal, found '" + t.text + "'");
        if (v > (std::numeric_limits<std::int64_t>::max() - d) / base) {
          fail(t, "integer literal '" + t.text + "' is too large");
        }
        v = v * base + d;
      }
      return v;
    }
    if (t.kind == Token::Kind::kIdent || is_punct("::")) {
      bool absolute = false;
      const std::string name = parse_scoped_name(absolute);
      for (const auto& candidate : candidates(name, absolute)) {
        if (auto it = local_constants_.find(candidate); it != local_constants_.end()) {
          return it->second;
        }
        if (auto v = existing_.find_constant(candidate)) return *v;
      }
      fail(t, "unknown integer constant '" + name + "'");
    }
    fail(t, "expected an integer constant expression, found " + describe(t));
  }

  const std::string& source_;
  const TypeRegistry& existing_;
  std::vector<Token> tokens_;
  std::map<int, std::string> comments_;
  std::size_t index_{0};
  std::vector<std::string> scope_;
  std::set<std::string> local_structs_;
  std::map<std::string, TypeSpec> local_typedefs_;
  std::map<std::string, std::int64_t> local_constants_;
  ParsedIdl result_;
};

}  // namespace

ParsedIdl parse_idl(std::string_view text, const std::string& source,
                    const TypeRegistry& existing) {
  Parser parser(text, source, existing);
  return parser.run();
}

bool same_definition(const StructDef& a, const StructDef& b) {
  if (a.name != b.name || a.fields.size() != b.fields.size()) return false;
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    if (a.fields[i].name != b.fields[i].name || a.fields[i].type != b.fields[i].type) {
      return false;
    }
  }
  return true;
}

}  // namespace hyfcq::introspection::detail
