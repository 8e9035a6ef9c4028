// Recursive-descent parser for the IDL subset described in idl.hpp
// (OMG IDL 4.2, "Building Block Core Data Types" and a few extras).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "hyq/idl/idl.hpp"

namespace hyq::idl {

std::size_t primitive_size(Primitive p) {
  switch (p) {
    case Primitive::kBool:
    case Primitive::kOctet:
    case Primitive::kChar:
    case Primitive::kInt8:
      return 1;
    case Primitive::kInt16:
    case Primitive::kUInt16:
      return 2;
    case Primitive::kInt32:
    case Primitive::kUInt32:
    case Primitive::kFloat32:
      return 4;
    case Primitive::kInt64:
    case Primitive::kUInt64:
    case Primitive::kFloat64:
      return 8;
  }
  return 1;
}

const char* primitive_name(Primitive p) {
  switch (p) {
    case Primitive::kBool:
      return "boolean";
    case Primitive::kOctet:
      return "octet";
    case Primitive::kChar:
      return "char";
    case Primitive::kInt8:
      return "int8";
    case Primitive::kInt16:
      return "short";
    case Primitive::kUInt16:
      return "unsigned short";
    case Primitive::kInt32:
      return "long";
    case Primitive::kUInt32:
      return "unsigned long";
    case Primitive::kInt64:
      return "long long";
    case Primitive::kUInt64:
      return "unsigned long long";
    case Primitive::kFloat32:
      return "float";
    case Primitive::kFloat64:
      return "double";
  }
  return "?";
}

std::string type_name(const Type& type) {
  switch (type.kind) {
    case Type::Kind::kPrimitive:
      return primitive_name(type.primitive);
    case Type::Kind::kString:
      return type.size ? "string<" + std::to_string(type.size) + ">" : "string";
    case Type::Kind::kStruct:
      return type.struct_def->name;
    case Type::Kind::kEnum:
      return type.enum_def->name;
    case Type::Kind::kSequence:
      return "sequence<" + type_name(*type.element) + (type.size ? ", " + std::to_string(type.size) : "") + ">";
    case Type::Kind::kArray: {
      std::string dims;
      const Type* t = &type;
      for (; t->kind == Type::Kind::kArray; t = t->element.get()) dims += "[" + std::to_string(t->size) + "]";
      return type_name(*t) + dims;
    }
  }
  return "?";
}

const Member* StructDef::find_member(std::string_view member_name) const {
  for (const Member& m : members)
    if (m.name == member_name) return &m;
  return nullptr;
}

const char* EnumDef::name_of(std::int32_t value) const {
  for (const Enumerator& e : enumerators)
    if (e.value == value) return e.name.c_str();
  return nullptr;
}

namespace {

std::string_view strip_root(std::string_view name) {
  if (name.substr(0, 2) == "::") name.remove_prefix(2);
  return name;
}

struct Token {
  enum class Kind { kIdent, kInteger, kFloat, kString, kChar, kPunct, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;  // identifier, punctuation, or the literal's decoded value
  std::uint64_t integer = 0;
  double real = 0.0;
  int line = 0;
  int column = 0;
};

[[noreturn]] void fail_at(int line, int column, const std::string& message) {
  throw IdlError("line " + std::to_string(line) + ":" + std::to_string(column) + ": " + message);
}

// Splits the text into tokens, dropping whitespace, comments and
// preprocessor lines.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : s_(text) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    while (true) {
      skip_space_and_comments();
      Token t;
      t.line = line_;
      t.column = column();
      if (i_ >= s_.size()) {
        out.push_back(t);
        return out;
      }
      const char c = s_[i_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        t.kind = Token::Kind::kIdent;
        while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
          t.text += s_[i_++];
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && i_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_ + 1])))) {
        number(t);
      } else if (c == '"') {
        t.kind = Token::Kind::kString;
        ++i_;
        while (true) {
          if (i_ >= s_.size() || s_[i_] == '\n') fail_at(t.line, t.column, "unterminated string literal");
          if (s_[i_] == '"') break;
          t.text += character(t);
        }
        ++i_;
      } else if (c == '\'') {
        t.kind = Token::Kind::kChar;
        ++i_;
        if (i_ >= s_.size()) fail_at(t.line, t.column, "unterminated character literal");
        t.text = std::string(1, character(t));
        if (i_ >= s_.size() || s_[i_] != '\'') fail_at(t.line, t.column, "unterminated character literal");
        ++i_;
        t.integer = static_cast<unsigned char>(t.text[0]);
      } else if (c == ':' && i_ + 1 < s_.size() && s_[i_ + 1] == ':') {
        t.kind = Token::Kind::kPunct;
        t.text = "::";
        i_ += 2;
      } else if (std::string_view("{}()[]<>;,:=@+-*/%|&^~").find(c) != std::string_view::npos) {
        t.kind = Token::Kind::kPunct;
        t.text = std::string(1, c);
        ++i_;
      } else {
        char shown[16];
        if (std::isprint(static_cast<unsigned char>(c)))
          std::snprintf(shown, sizeof shown, "'%c'", c);
        else
          std::snprintf(shown, sizeof shown, "byte 0x%02X", static_cast<unsigned char>(c));
        fail_at(t.line, t.column, std::string("unexpected character ") + shown);
      }
      out.push_back(std::move(t));
    }
  }

 private:
  int column() const { return static_cast<int>(i_ - line_start_) + 1; }

  void newline() {
    ++line_;
    line_start_ = i_ + 1;
  }

  void skip_space_and_comments() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        newline();
        ++i_;
        at_line_start_ = true;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++i_;
      } else if (c == '#' && at_line_start_) {
        // Preprocessor line (#include, #ifndef, #pragma ...): ignored, the
        // schema text is self-contained. Honours backslash continuations.
        while (i_ < s_.size() && s_[i_] != '\n') {
          if (s_[i_] == '\\' && i_ + 1 < s_.size() && s_[i_ + 1] == '\n') {
            ++i_;
            newline();
          }
          ++i_;
        }
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        const int line = line_, col = column();
        i_ += 2;
        while (i_ + 1 < s_.size() && !(s_[i_] == '*' && s_[i_ + 1] == '/')) {
          if (s_[i_] == '\n') newline();
          ++i_;
        }
        if (i_ + 1 >= s_.size()) fail_at(line, col, "unterminated /* comment");
        i_ += 2;
      } else {
        at_line_start_ = false;
        return;
      }
    }
  }

  void number(Token& t) {
    const std::size_t start = i_;
    if (s_[i_] == '0' && i_ + 1 < s_.size() && (s_[i_ + 1] == 'x' || s_[i_ + 1] == 'X')) {
      i_ += 2;
      while (i_ < s_.size() && std::isxdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    } else {
      bool real = false;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      if (i_ < s_.size() && s_[i_] == '.') {
        real = true;
        ++i_;
        while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      }
      if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
        real = true;
        ++i_;
        if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
        while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      }
      if (real) {
        t.kind = Token::Kind::kFloat;
        t.text = std::string(s_.substr(start, i_ - start));
        t.real = std::strtod(t.text.c_str(), nullptr);
        if (i_ < s_.size() && (s_[i_] == 'd' || s_[i_] == 'D'))
          fail_at(t.line, t.column, "fixed-point literals are not supported");
        return;
      }
    }
    if (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      fail_at(t.line, t.column, "malformed number");
    t.kind = Token::Kind::kInteger;
    t.text = std::string(s_.substr(start, i_ - start));
    errno = 0;
    const bool octal = t.text.size() > 1 && t.text[0] == '0' && t.text[1] != 'x' && t.text[1] != 'X';
    t.integer = std::strtoull(t.text.c_str(), nullptr, octal ? 8 : 0);
    if (errno == ERANGE) fail_at(t.line, t.column, "integer literal out of range: " + t.text);
  }

  // One (possibly escaped) character of a string or char literal.
  char character(const Token& t) {
    char c = s_[i_++];
    if (c != '\\') return c;
    if (i_ >= s_.size()) fail_at(t.line, t.column, "unterminated escape sequence");
    c = s_[i_++];
    switch (c) {
      case 'n':
        return '\n';
      case 't':
        return '\t';
      case 'v':
        return '\v';
      case 'b':
        return '\b';
      case 'r':
        return '\r';
      case 'f':
        return '\f';
      case 'a':
        return '\a';
      case '0':
        return '\0';
      case 'x': {
        int v = 0, n = 0;
        while (n < 2 && i_ < s_.size() && std::isxdigit(static_cast<unsigned char>(s_[i_]))) {
          v = v * 16 +
              (std::isdigit(static_cast<unsigned char>(s_[i_])) ? s_[i_] - '0' : std::tolower(s_[i_]) - 'a' + 10);
          ++i_;
          ++n;
        }
        return static_cast<char>(v);
      }
      default:
        return c;  // \\ \" \' \?
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
  bool at_line_start_ = true;
};

}  // namespace

class Parser {
 public:
  Parser(std::string_view text, IdlSchema& out) : tokens_(Lexer(text).run()), schema_(out) {}

  void specification() {
    while (peek().kind != Token::Kind::kEnd) definition();
  }

 private:
  struct Annotations {
    bool key = false;
    std::optional<std::int64_t> value;  // @value(N) of an enumerator
  };

  // ---- tokens -------------------------------------------------------------

  const Token& peek(std::size_t ahead = 0) const {
    const std::size_t i = std::min(pos_ + ahead, tokens_.size() - 1);
    return tokens_[i];
  }
  const Token& next() {
    const Token& t = peek();
    if (pos_ < tokens_.size() - 1) ++pos_;
    return t;
  }
  bool is_punct(const char* p, std::size_t ahead = 0) const {
    return peek(ahead).kind == Token::Kind::kPunct && peek(ahead).text == p;
  }
  bool is_ident(const char* word) const { return peek().kind == Token::Kind::kIdent && peek().text == word; }
  bool accept(const char* p) {
    if (!is_punct(p)) return false;
    next();
    return true;
  }
  [[noreturn]] void error(const Token& at, const std::string& message) const { fail_at(at.line, at.column, message); }
  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Token::Kind::kEnd:
        return "end of text";
      case Token::Kind::kString:
        return "string literal";
      default:
        return "'" + t.text + "'";
    }
  }
  void expect(const char* p, const char* context) {
    if (!accept(p)) error(peek(), std::string("expected '") + p + "' " + context + ", found " + describe(peek()));
  }
  std::string identifier(const char* context) {
    if (peek().kind != Token::Kind::kIdent)
      error(peek(), std::string("expected an identifier ") + context + ", found " + describe(peek()));
    return next().text;
  }

  // ---- names and scopes ---------------------------------------------------

  std::string qualify(const std::string& name) const {
    std::string q;
    for (const std::string& s : scope_) q += s + "::";
    return q + name;
  }

  // A scoped name as written: "A", "a::B", "::a::B".
  std::string scoped_name(const char* context) {
    std::string name;
    if (accept("::")) name = "::";
    name += identifier(context);
    while (is_punct("::")) {
      next();
      name += "::" + identifier(context);
    }
    return name;
  }

  // Resolves a name from the innermost scope outwards (IDL scoping rules) to
  // the fully qualified name of a declared symbol, or "" if none.
  template <class Pred>
  std::string resolve(const std::string& name, Pred declared) const {
    if (name.rfind("::", 0) == 0) {
      const std::string absolute = name.substr(2);
      return declared(absolute) ? absolute : "";
    }
    for (std::size_t depth = scope_.size() + 1; depth-- > 0;) {
      std::string candidate;
      for (std::size_t i = 0; i < depth; ++i) candidate += scope_[i] + "::";
      candidate += name;
      if (declared(candidate)) return candidate;
    }
    return "";
  }

  StructDef* struct_named(const std::string& qualified) const {
    for (const auto& s : schema_.structs_)
      if (s->name == qualified) return s.get();
    return nullptr;
  }
  EnumDef* enum_named(const std::string& qualified) const {
    for (const auto& e : schema_.enums_)
      if (e->name == qualified) return e.get();
    return nullptr;
  }
  bool declared(const std::string& qualified) const {
    return struct_named(qualified) || enum_named(qualified) || schema_.typedefs_.count(qualified) ||
           schema_.constants_.count(qualified) || enumerators_.count(qualified);
  }
  void declare(const Token& at, const std::string& qualified) {
    if (declared(qualified)) error(at, "'" + qualified + "' is already declared");
  }

  // ---- definitions --------------------------------------------------------

  void definition() {
    annotations();
    const Token& t = peek();
    if (accept(";")) return;
    if (t.kind != Token::Kind::kIdent) error(t, "expected a definition, found " + describe(t));
    const std::string word = t.text;
    if (word == "module") {
      module_def();
    } else if (word == "struct") {
      struct_def();
    } else if (word == "enum") {
      enum_def();
    } else if (word == "typedef") {
      typedef_def();
    } else if (word == "const") {
      const_def();
    } else if (word == "union" || word == "bitmask" || word == "bitset" || word == "interface" || word == "exception" ||
               word == "valuetype" || word == "native" || word == "import" || word == "abstract" || word == "local" ||
               word == "eventtype" || word == "component") {
      error(t, "unsupported IDL construct '" + word + "'");
    } else {
      error(t, "expected a definition, found " + describe(t));
    }
  }

  void module_def() {
    next();  // module
    const std::string name = identifier("after 'module'");
    expect("{", "after the module name");
    scope_.push_back(name);
    while (!is_punct("}")) {
      if (peek().kind == Token::Kind::kEnd) error(peek(), "missing '}' closing module " + name);
      definition();
    }
    next();
    scope_.pop_back();
    expect(";", "after the module");
  }

  void struct_def() {
    next();  // struct
    const Token& name_token = peek();
    const std::string qualified = qualify(identifier("after 'struct'"));
    StructDef* def = struct_named(qualified);
    if (def == nullptr) {
      declare(name_token, qualified);
      schema_.structs_.push_back(std::make_unique<StructDef>());
      def = schema_.structs_.back().get();
      def->name = qualified;
    } else if (def->defined) {
      if (is_punct(";")) {  // a forward declaration after the definition
        next();
        return;
      }
      error(name_token, "struct '" + qualified + "' is already defined");
    }
    if (accept(";")) return;  // forward declaration
    if (accept(":")) {
      const Token& base_token = peek();
      const std::string base_name = scoped_name("naming the base struct");
      const StructDef* base = struct_named(resolve(base_name, [&](const std::string& q) { return struct_named(q); }));
      if (base == nullptr || !base->defined) error(base_token, "unknown base struct '" + base_name + "'");
      def->members = base->members;  // XCDR: base members first
    }
    expect("{", "opening the struct body");
    while (!accept("}")) {
      if (peek().kind == Token::Kind::kEnd) error(peek(), "missing '}' closing struct " + qualified);
      const Annotations a = annotations();
      if (is_punct("}")) error(peek(), "annotation without a member");
      const Type base = type_spec();
      do {
        const Token& member_token = peek();
        Member m;
        m.name = identifier("naming a member");
        m.type = array_dims(base);
        m.key = a.key;
        if (def->find_member(m.name)) error(member_token, "duplicate member '" + m.name + "'");
        def->members.push_back(std::move(m));
      } while (accept(","));
      expect(";", "after the member declaration");
    }
    def->defined = true;
    expect(";", "after the struct");
  }

  void enum_def() {
    next();  // enum
    const Token& name_token = peek();
    const std::string qualified = qualify(identifier("after 'enum'"));
    declare(name_token, qualified);
    auto def = std::make_unique<EnumDef>();
    def->name = qualified;
    expect("{", "opening the enum body");
    std::int64_t value = 0;
    do {
      if (is_punct("}")) break;  // trailing comma
      const Annotations a = annotations();
      const Token& t = peek();
      Enumerator e;
      e.name = identifier("naming an enumerator");
      if (a.value) value = *a.value;
      if (value < INT32_MIN || value > INT32_MAX) error(t, "enumerator value out of range");
      e.value = static_cast<std::int32_t>(value++);
      // Enumerators are declared in the scope enclosing the enum.
      const std::string q = qualify(e.name);
      declare(t, q);
      enumerators_[q] = e.value;
      def->enumerators.push_back(std::move(e));
    } while (accept(","));
    expect("}", "closing the enum");
    expect(";", "after the enum");
    if (def->enumerators.empty()) error(name_token, "enum '" + qualified + "' has no enumerators");
    schema_.enums_.push_back(std::move(def));
  }

  void typedef_def() {
    next();  // typedef
    annotations();
    const Type base = type_spec();
    do {
      const Token& t = peek();
      const std::string qualified = qualify(identifier("naming the typedef"));
      declare(t, qualified);
      schema_.typedefs_[qualified] = array_dims(base);
    } while (accept(","));
    expect(";", "after the typedef");
  }

  void const_def() {
    next();  // const
    const Type type = type_spec();
    const Token& t = peek();
    const std::string qualified = qualify(identifier("naming the constant"));
    expect("=", "after the constant's name");
    Constant c = expression();
    const bool integer_type = (type.kind == Type::Kind::kPrimitive && type.primitive != Primitive::kFloat32 &&
                               type.primitive != Primitive::kFloat64 && type.primitive != Primitive::kBool) ||
                              type.kind == Type::Kind::kEnum;
    if (integer_type && c.kind == Constant::Kind::kFloat) error(t, "integer constant with a floating-point value");
    if (!integer_type && type.kind == Type::Kind::kPrimitive && c.kind == Constant::Kind::kInteger &&
        type.primitive != Primitive::kBool) {
      c.kind = Constant::Kind::kFloat;
      c.real = static_cast<double>(c.integer);
    }
    declare(t, qualified);
    schema_.constants_[qualified] = c;
    expect(";", "after the constant");
  }

  // @name, @name(...) ... Only @key and @value matter here.
  Annotations annotations() {
    Annotations out;
    while (is_punct("@")) {
      next();
      const std::string name = scoped_name("naming the annotation");
      if (name == "annotation") {  // an annotation declaration: skip it
        identifier("naming the annotation");
        skip_balanced("{", "}");
        accept(";");
        continue;
      }
      if (name == "optional")  // changes the wire format: not supported
        error(peek(), "unsupported annotation '@optional'");
      if (!is_punct("(")) {
        if (name == "key") out.key = true;
        continue;
      }
      if (name == "key" || name == "value") {
        next();  // (
        const Token& t = peek();
        const Constant c = expression();
        expect(")", "closing the annotation");
        if (name == "key") {
          out.key = c.kind == Constant::Kind::kBool ? c.boolean : c.integer != 0;
        } else {
          if (c.kind != Constant::Kind::kInteger) error(t, "@value needs an integer");
          out.value = c.integer;
        }
      } else {
        skip_balanced("(", ")");
      }
    }
    return out;
  }

  void skip_balanced(const char* open, const char* close) {
    expect(open, "");
    int depth = 1;
    while (depth > 0) {
      if (peek().kind == Token::Kind::kEnd) error(peek(), std::string("missing '") + close + "'");
      if (is_punct(open)) ++depth;
      if (is_punct(close)) --depth;
      next();
    }
  }

  // ---- types --------------------------------------------------------------

  static Type primitive(Primitive p) {
    Type t;
    t.kind = Type::Kind::kPrimitive;
    t.primitive = p;
    return t;
  }

  Type type_spec() {
    const Token& t = peek();
    if (t.kind != Token::Kind::kIdent && !is_punct("::")) error(t, "expected a type, found " + describe(t));
    const std::string word = t.kind == Token::Kind::kIdent ? t.text : "";
    static const std::map<std::string, Primitive> kSimple = {
        {"boolean", Primitive::kBool},  {"octet", Primitive::kOctet},    {"char", Primitive::kChar},
        {"int8", Primitive::kInt8},     {"uint8", Primitive::kOctet},    {"short", Primitive::kInt16},
        {"int16", Primitive::kInt16},   {"uint16", Primitive::kUInt16},  {"int32", Primitive::kInt32},
        {"uint32", Primitive::kUInt32}, {"int64", Primitive::kInt64},    {"uint64", Primitive::kUInt64},
        {"float", Primitive::kFloat32}, {"double", Primitive::kFloat64},
    };
    if (const auto it = kSimple.find(word); it != kSimple.end()) {
      next();
      return primitive(it->second);
    }
    if (word == "long") {
      next();
      if (is_ident("double")) error(t, "unsupported type 'long double'");
      if (is_ident("long")) {
        next();
        return primitive(Primitive::kInt64);
      }
      return primitive(Primitive::kInt32);
    }
    if (word == "unsigned") {
      next();
      if (is_ident("short")) {
        next();
        return primitive(Primitive::kUInt16);
      }
      if (is_ident("long")) {
        next();
        if (is_ident("long")) {
          next();
          return primitive(Primitive::kUInt64);
        }
        return primitive(Primitive::kUInt32);
      }
      error(peek(), "expected 'short' or 'long' after 'unsigned'");
    }
    if (word == "string") {
      next();
      Type s;
      s.kind = Type::Kind::kString;
      if (accept("<")) {
        s.size = positive(expression(), t, "string bound");
        expect(">", "closing the string bound");
      }
      return s;
    }
    if (word == "sequence") {
      next();
      expect("<", "after 'sequence'");
      Type s;
      s.kind = Type::Kind::kSequence;
      s.element = std::make_shared<const Type>(type_spec());
      if (accept(",")) s.size = positive(expression(), t, "sequence bound");
      expect(">", "closing the sequence");
      return s;
    }
    if (word == "wchar" || word == "wstring" || word == "fixed" || word == "any" || word == "map" || word == "Object" ||
        word == "ValueBase")
      error(t, "unsupported type '" + word + "'");

    const std::string name = scoped_name("naming a type");
    const std::string q = resolve(name, [&](const std::string& c) { return declared(c); });
    if (StructDef* s = struct_named(q)) {
      Type out;
      out.kind = Type::Kind::kStruct;
      out.struct_def = s;
      return out;
    }
    if (EnumDef* e = enum_named(q)) {
      Type out;
      out.kind = Type::Kind::kEnum;
      out.enum_def = e;
      return out;
    }
    if (const auto it = schema_.typedefs_.find(q); it != schema_.typedefs_.end()) return it->second;
    error(t, "unknown type '" + name + "'");
  }

  // Declarator dimensions: name[N][M] -> Array(N, Array(M, base)).
  Type array_dims(const Type& base) {
    std::vector<std::uint32_t> dims;
    while (is_punct("[")) {
      const Token& t = next();
      dims.push_back(positive(expression(), t, "array size"));
      expect("]", "closing the array size");
    }
    Type out = base;
    for (std::size_t i = dims.size(); i-- > 0;) {
      Type a;
      a.kind = Type::Kind::kArray;
      a.size = dims[i];
      a.element = std::make_shared<const Type>(std::move(out));
      out = std::move(a);
    }
    return out;
  }

  std::uint32_t positive(const Constant& c, const Token& at, const char* what) const {
    if (c.kind != Constant::Kind::kInteger) error(at, std::string(what) + " must be an integer");
    if (c.integer <= 0 || c.integer > (1 << 24))
      error(at, std::string(what) + " out of range: " + std::to_string(c.integer));
    return static_cast<std::uint32_t>(c.integer);
  }

  // ---- constant expressions ----------------------------------------------

  Constant expression() { return or_expr(); }

  Constant or_expr() {
    Constant a = xor_expr();
    while (is_punct("|")) {
      const Token& t = next();
      a = integer_op(a, xor_expr(), t, [](std::int64_t x, std::int64_t y) { return x | y; });
    }
    return a;
  }
  Constant xor_expr() {
    Constant a = and_expr();
    while (is_punct("^")) {
      const Token& t = next();
      a = integer_op(a, and_expr(), t, [](std::int64_t x, std::int64_t y) { return x ^ y; });
    }
    return a;
  }
  Constant and_expr() {
    Constant a = additive();
    while (is_punct("&")) {
      const Token& t = next();
      a = integer_op(a, additive(), t, [](std::int64_t x, std::int64_t y) { return x & y; });
    }
    return a;
  }
  Constant additive() {
    Constant a = multiplicative();
    while (is_punct("+") || is_punct("-")) {
      const Token& t = next();
      a = arithmetic(a, multiplicative(), t, t.text[0]);
    }
    return a;
  }
  Constant multiplicative() {
    Constant a = unary();
    while (is_punct("*") || is_punct("/") || is_punct("%")) {
      const Token& t = next();
      a = arithmetic(a, unary(), t, t.text[0]);
    }
    return a;
  }
  Constant unary() {
    if (is_punct("-") || is_punct("+") || is_punct("~")) {
      const Token& t = next();
      Constant c = unary();
      if (c.kind != Constant::Kind::kInteger && c.kind != Constant::Kind::kFloat)
        error(t, "unary operator on a non-number");
      if (t.text == "-") {
        c.integer = -c.integer;
        c.real = -c.real;
      } else if (t.text == "~") {
        if (c.kind != Constant::Kind::kInteger) error(t, "'~' needs an integer");
        c.integer = ~c.integer;
      }
      return c;
    }
    return primary();
  }
  Constant primary() {
    const Token& t = peek();
    Constant c;
    switch (t.kind) {
      case Token::Kind::kInteger:
        next();
        if (t.integer > static_cast<std::uint64_t>(INT64_MAX)) error(t, "integer literal too large");
        c.integer = static_cast<std::int64_t>(t.integer);
        return c;
      case Token::Kind::kChar:
        next();
        c.integer = static_cast<std::int64_t>(t.integer);
        return c;
      case Token::Kind::kFloat:
        next();
        c.kind = Constant::Kind::kFloat;
        c.real = t.real;
        return c;
      case Token::Kind::kString:
        c.kind = Constant::Kind::kString;
        while (peek().kind == Token::Kind::kString) c.text += next().text;  // "a" "b" concatenates
        return c;
      default:
        break;
    }
    if (accept("(")) {
      c = expression();
      expect(")", "closing the parenthesis");
      return c;
    }
    if (is_ident("TRUE") || is_ident("FALSE")) {
      c.kind = Constant::Kind::kBool;
      c.boolean = next().text == "TRUE";
      c.integer = c.boolean ? 1 : 0;
      return c;
    }
    if (t.kind == Token::Kind::kIdent || is_punct("::")) {
      const std::string name = scoped_name("in an expression");
      const std::string q = resolve(
          name, [&](const std::string& s) { return schema_.constants_.count(s) > 0 || enumerators_.count(s) > 0; });
      if (const auto it = schema_.constants_.find(q); it != schema_.constants_.end()) return it->second;
      if (const auto it = enumerators_.find(q); it != enumerators_.end()) {
        c.integer = it->second;
        return c;
      }
      error(t, "unknown constant '" + name + "'");
    }
    error(t, "expected a constant expression, found " + describe(t));
  }

  template <class Op>
  Constant integer_op(const Constant& a, const Constant& b, const Token& at, Op op) const {
    if (a.kind != Constant::Kind::kInteger || b.kind != Constant::Kind::kInteger)
      error(at, "'" + at.text + "' needs integer operands");
    Constant c;
    c.integer = op(a.integer, b.integer);
    return c;
  }

  Constant arithmetic(const Constant& a, const Constant& b, const Token& at, char op) const {
    const auto number = [](const Constant& k) {
      return k.kind == Constant::Kind::kInteger || k.kind == Constant::Kind::kFloat;
    };
    if (!number(a) || !number(b)) error(at, "'" + at.text + "' needs numeric operands");
    Constant c;
    if (a.kind == Constant::Kind::kInteger && b.kind == Constant::Kind::kInteger) {
      if ((op == '/' || op == '%') && b.integer == 0) error(at, "division by zero");
      switch (op) {
        case '+':
          c.integer = a.integer + b.integer;
          break;
        case '-':
          c.integer = a.integer - b.integer;
          break;
        case '*':
          c.integer = a.integer * b.integer;
          break;
        case '/':
          c.integer = a.integer / b.integer;
          break;
        default:
          c.integer = a.integer % b.integer;
          break;
      }
      return c;
    }
    const double x = a.kind == Constant::Kind::kFloat ? a.real : static_cast<double>(a.integer);
    const double y = b.kind == Constant::Kind::kFloat ? b.real : static_cast<double>(b.integer);
    c.kind = Constant::Kind::kFloat;
    switch (op) {
      case '+':
        c.real = x + y;
        break;
      case '-':
        c.real = x - y;
        break;
      case '*':
        c.real = x * y;
        break;
      case '/':
        c.real = x / y;
        break;
      default:
        error(at, "'%' needs integer operands");
    }
    return c;
  }

  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  IdlSchema& schema_;
  std::vector<std::string> scope_;
  std::map<std::string, std::int32_t> enumerators_;  // qualified name -> value
};

const StructDef* IdlSchema::find_struct(std::string_view name) const {
  name = strip_root(name);
  for (const auto& s : structs_)
    if (s->name == name) return s.get();
  return nullptr;
}

const EnumDef* IdlSchema::find_enum(std::string_view name) const {
  name = strip_root(name);
  for (const auto& e : enums_)
    if (e->name == name) return e.get();
  return nullptr;
}

const Constant* IdlSchema::find_constant(std::string_view name) const {
  const auto it = constants_.find(strip_root(name));
  return it == constants_.end() ? nullptr : &it->second;
}

IdlSchema parse_idl(std::string_view text) {
  IdlSchema schema;
  Parser(text, schema).specification();
  return schema;
}

}  // namespace hyq::idl
