#include "idl_model.h"

#include <cctype>
#include <set>

namespace saviour::idl {
namespace {

struct Token {
  enum class Kind { kIdent, kNumber, kString, kPunct, kEnd };
  Kind kind;
  std::string text;
  int line;
  std::string trailing_comment;  // a // comment that follows on the same line
  std::string leading_comment;   // // comment lines directly above
};

class Lexer {
 public:
  explicit Lexer(const std::string& text) : text_(text) {}

  bool Run(std::vector<Token>* tokens, std::string* error) {
    std::string pending_comment;
    while (true) {
      // Skip whitespace; collect comments.
      bool progressed = true;
      while (progressed) {
        progressed = false;
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
          if (text_[pos_] == '\n') ++line_;
          ++pos_;
          progressed = true;
        }
        if (text_.compare(pos_, 2, "//") == 0) {
          size_t end = text_.find('\n', pos_);
          if (end == std::string::npos) end = text_.size();
          std::string comment = Trim(text_.substr(pos_ + 2, end - pos_ - 2));
          if (!tokens->empty() && tokens->back().line == line_) {
            AppendLine(&tokens->back().trailing_comment, comment);
          } else {
            AppendLine(&pending_comment, comment);
          }
          pos_ = end;
          progressed = true;
        } else if (text_.compare(pos_, 2, "/*") == 0) {
          size_t end = text_.find("*/", pos_ + 2);
          if (end == std::string::npos) {
            *error = std::to_string(line_) + ": unterminated /* comment";
            return false;
          }
          for (size_t i = pos_; i < end; ++i) line_ += text_[i] == '\n';
          pos_ = end + 2;
          progressed = true;
        }
      }
      if (pos_ >= text_.size()) {
        tokens->push_back({Token::Kind::kEnd, "", line_, "", pending_comment});
        return true;
      }
      Token token{Token::Kind::kPunct, "", line_, "", pending_comment};
      pending_comment.clear();
      const char c = text_[pos_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        size_t start = pos_;
        while (pos_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
          ++pos_;
        }
        token.kind = Token::Kind::kIdent;
        token.text = text_.substr(start, pos_ - start);
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 ((c == '-' || c == '.') && pos_ + 1 < text_.size() &&
                  std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])))) {
        size_t start = pos_++;
        while (pos_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.' ||
                ((text_[pos_] == '-' || text_[pos_] == '+') &&
                 (text_[pos_ - 1] == 'e' || text_[pos_ - 1] == 'E')))) {
          ++pos_;
        }
        token.kind = Token::Kind::kNumber;
        token.text = text_.substr(start, pos_ - start);
      } else if (c == '"') {
        size_t end = text_.find('"', pos_ + 1);
        if (end == std::string::npos) {
          *error = std::to_string(line_) + ": unterminated string literal";
          return false;
        }
        token.kind = Token::Kind::kString;
        token.text = text_.substr(pos_ + 1, end - pos_ - 1);
        pos_ = end + 1;
      } else if (text_.compare(pos_, 2, "::") == 0) {
        token.text = "::";
        pos_ += 2;
      } else if (std::string("{}<>;,[]=@()#").find(c) != std::string::npos) {
        token.text = std::string(1, c);
        ++pos_;
      } else {
        *error = std::to_string(line_) + ": unexpected character '" + std::string(1, c) + "'";
        return false;
      }
      tokens->push_back(std::move(token));
    }
  }

 private:
  static std::string Trim(const std::string& s) {
    size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
  }
  static void AppendLine(std::string* out, const std::string& line) {
    if (!out->empty()) *out += ' ';
    *out += line;
  }

  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
};

const std::set<std::string>& Primitives() {
  static const std::set<std::string> kPrimitives = {"boolean", "octet",  "char",  "int8",   "uint8",
                                                    "int16",   "uint16", "int32", "uint32", "int64",
                                                    "uint64",  "float",  "double"};
  return kPrimitives;
}

class Parser {
 public:
  Parser(std::string path, std::vector<Token> tokens)
      : path_(std::move(path)), tokens_(std::move(tokens)) {}

  std::optional<File> Run(std::string* error) {
    File file;
    file.path = path_;
    while (Peek().kind != Token::Kind::kEnd && ok_) {
      if (Peek().text == "#") {
        Next();
        const std::string directive = Next().text;
        if (directive == "include") {
          if (Peek().kind != Token::Kind::kString) Fail("#include needs a \"path\"");
          file.includes.push_back(Next().text);
        } else if (directive == "ifndef" || directive == "define") {
          Ident("include guard name");  // include guards: fastddsgen's preprocessor uses them
        } else if (directive != "endif") {
          Fail("unsupported directive #" + directive + " (#include and include guards only)");
        }
      } else if (Peek().text == "module") {
        ParseModule(&file, "");
      } else {
        Fail("expected #include or module, found '" + Peek().text + "'");
      }
    }
    if (!ok_) {
      *error = path_ + ":" + error_;
      return std::nullopt;
    }
    return file;
  }

 private:
  const Token& Peek() const { return tokens_[index_]; }
  const Token& Next() {
    const Token& t = tokens_[index_];
    if (t.kind != Token::Kind::kEnd) ++index_;
    return t;
  }
  void Fail(const std::string& reason) { FailAt(Peek().line, reason); }
  void FailAt(int line, const std::string& reason) {
    if (!ok_) return;
    ok_ = false;
    error_ = std::to_string(line) + ": " + reason;
    index_ = tokens_.size() - 1;
  }
  void Expect(const std::string& text) {
    if (Peek().text != text) {
      Fail("expected '" + text + "', found '" + Peek().text + "'");
      return;
    }
    Next();
  }
  std::string Ident(const char* what) {
    if (Peek().kind != Token::Kind::kIdent) {
      Fail(std::string("expected ") + what + ", found '" + Peek().text + "'");
      return "";
    }
    return Next().text;
  }

  void ParseModule(File* file, const std::string& scope) {
    Expect("module");
    const std::string name = Ident("module name");
    const std::string inner = scope.empty() ? name : scope + "::" + name;
    Expect("{");
    ConstantModule constants{inner, {}};
    while (ok_ && Peek().text != "}") {
      if (Peek().kind == Token::Kind::kEnd) return Fail("missing '}' of module " + name);
      if (Peek().text == "module") {
        ParseModule(file, inner);
      } else if (Peek().text == "const") {
        constants.constants.push_back(ParseConstant());
      } else if (Peek().text == "@" || Peek().text == "struct") {
        file->structs.push_back(ParseStruct(inner));
      } else if (Peek().text == ";") {
        Next();
      } else {
        Fail("expected module, struct or const, found '" + Peek().text + "'");
      }
    }
    Expect("}");
    Expect(";");
    if (!constants.constants.empty()) file->constant_modules.push_back(std::move(constants));
  }

  Constant ParseConstant() {
    Expect("const");
    Constant constant;
    constant.type = ParseType();
    constant.name = Ident("constant name");
    Expect("=");
    if (Peek().kind != Token::Kind::kNumber && Peek().kind != Token::Kind::kString &&
        Peek().text != "TRUE" && Peek().text != "FALSE") {
      Fail("expected a literal value for constant " + constant.name);
    }
    const Token& value = Next();
    constant.value = value.kind == Token::Kind::kString ? "\"" + value.text + "\"" : value.text;
    Expect(";");
    return constant;
  }

  // Reads annotations; returns their names.
  std::vector<std::string> ParseAnnotations(std::string* doc) {
    std::vector<std::string> names;
    while (ok_ && Peek().text == "@") {
      if (doc->empty()) *doc = Peek().leading_comment;
      Next();
      names.push_back(Ident("annotation name"));
      if (Peek().text == "(") {
        while (ok_ && Next().text != ")") {
          if (Peek().kind == Token::Kind::kEnd) Fail("unterminated annotation arguments");
        }
      }
    }
    return names;
  }

  Struct ParseStruct(const std::string& scope) {
    Struct s;
    std::string doc;
    for (const std::string& a : ParseAnnotations(&doc)) {
      if (a == "final") {
        s.is_final = true;
      } else {
        Fail("unsupported struct annotation @" + a + " (Saviour types are @final)");
      }
    }
    if (doc.empty()) doc = Peek().leading_comment;
    s.doc = doc;
    const int line = Peek().line;
    Expect("struct");
    const std::string name = Ident("struct name");
    s.scoped_name = scope + "::" + name;
    Expect("{");
    while (ok_ && Peek().text != "}") {
      if (Peek().kind == Token::Kind::kEnd) {
        Fail("missing '}' of struct " + name);
        break;
      }
      Member m;
      std::string member_doc;
      for (const std::string& a : ParseAnnotations(&member_doc)) {
        if (a == "key") {
          m.is_key = true;
        } else {
          Fail("unsupported member annotation @" + a);
        }
      }
      m.type = ParseType();
      m.name = Ident("member name");
      while (ok_ && Peek().text == "[") {
        Next();
        if (Peek().kind != Token::Kind::kNumber) Fail("array dimension must be a number");
        m.array_dims.push_back(std::stoi(Next().text));
        Expect("]");
      }
      const Token& semicolon = Peek();
      Expect(";");
      m.doc = semicolon.trailing_comment;
      s.members.push_back(std::move(m));
    }
    Expect("}");
    Expect(";");
    if (s.members.empty()) FailAt(line, "struct " + name + " has no members (not valid in IDL 4)");
    if (!s.is_final)
      FailAt(line, "struct " + name + " must be @final for Fast DDS/Cyclone interop");
    return s;
  }

  TypeRef ParseType() {
    TypeRef type;
    if (Peek().kind != Token::Kind::kIdent) {
      Fail("expected a type, found '" + Peek().text + "'");
      return type;
    }
    const std::string first = Next().text;
    if (first == "sequence") {
      type.kind = TypeRef::Kind::kSequence;
      Expect("<");
      type.element.push_back(ParseType());
      if (Peek().text == ",") {
        Next();
        type.bound = std::stoi(Next().text);
      }
      Expect(">");
    } else if (first == "string") {
      type.kind = TypeRef::Kind::kString;
      type.name = "string";
      if (Peek().text == "<") {
        Next();
        type.bound = std::stoi(Next().text);
        Expect(">");
      }
    } else if (first == "unsigned" || first == "long" || first == "short") {
      Fail("use IDL 4 fixed-width types (int32, uint64, ...), not '" + first + "'");
    } else if (Primitives().count(first)) {
      type.kind = TypeRef::Kind::kPrimitive;
      type.name = first;
    } else {
      type.kind = TypeRef::Kind::kNamed;
      type.name = first;
      while (Peek().text == "::") {
        Next();
        type.name += "::" + Ident("scoped name part");
      }
    }
    return type;
  }

  std::string path_;
  std::vector<Token> tokens_;
  size_t index_ = 0;
  bool ok_ = true;
  std::string error_;
};

}  // namespace

std::optional<File> ParseIdl(const std::string& path, const std::string& text, std::string* error) {
  std::vector<Token> tokens;
  std::string lex_error;
  if (!Lexer(text).Run(&tokens, &lex_error)) {
    *error = path + ":" + lex_error;
    return std::nullopt;
  }
  return Parser(path, std::move(tokens)).Run(error);
}

std::string RosNameOf(const std::string& scoped_name) {
  const std::string marker = "::dds_::";
  size_t at = scoped_name.find(marker);
  std::string prefix = scoped_name;
  std::string base;
  if (at != std::string::npos && scoped_name.back() == '_') {
    prefix = scoped_name.substr(0, at);
    base = scoped_name.substr(at + marker.size());
    base.pop_back();
  }
  std::string out;
  for (size_t i = 0; i < prefix.size(); ++i) {
    if (prefix.compare(i, 2, "::") == 0) {
      out += '/';
      ++i;
    } else {
      out += prefix[i];
    }
  }
  return base.empty() ? out : out + "/" + base;
}

}  // namespace saviour::idl
