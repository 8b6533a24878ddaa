#include "saviour/launch/substitution.h"

#include <cctype>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace saviour::launch {
namespace {

// Recursive-descent parser over "expr := term (('+'|'-') term)*", etc.
class ExpressionParser {
 public:
  explicit ExpressionParser(const std::string& text) : text_(text) {}

  Result<long long> Parse() {
    Result<long long> value = Sum();
    if (!value.ok()) return value;
    SkipSpace();
    if (at_ != text_.size()) return Error("unexpected '" + text_.substr(at_) + "'");
    return value;
  }

 private:
  Result<long long> Sum() {
    Result<long long> left = Product();
    while (left.ok()) {
      SkipSpace();
      if (at_ >= text_.size() || (text_[at_] != '+' && text_[at_] != '-')) break;
      const char op = text_[at_++];
      Result<long long> right = Product();
      if (!right.ok()) return right;
      left = op == '+' ? left.value() + right.value() : left.value() - right.value();
    }
    return left;
  }

  Result<long long> Product() {
    Result<long long> left = Unary();
    while (left.ok()) {
      SkipSpace();
      if (at_ >= text_.size() || (text_[at_] != '*' && text_[at_] != '/' && text_[at_] != '%')) {
        break;
      }
      const char op = text_[at_++];
      Result<long long> right = Unary();
      if (!right.ok()) return right;
      if (op != '*' && right.value() == 0) return Error("division by zero");
      left = op == '*'   ? left.value() * right.value()
             : op == '/' ? left.value() / right.value()
                         : left.value() % right.value();
    }
    return left;
  }

  Result<long long> Unary() {
    SkipSpace();
    if (at_ < text_.size() && text_[at_] == '-') {
      ++at_;
      Result<long long> value = Unary();
      if (!value.ok()) return value;
      return -value.value();
    }
    if (at_ < text_.size() && text_[at_] == '(') {
      ++at_;
      Result<long long> value = Sum();
      if (!value.ok()) return value;
      SkipSpace();
      if (at_ >= text_.size() || text_[at_] != ')') return Error("missing ')'");
      ++at_;
      return value;
    }
    const size_t start = at_;
    while (at_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[at_]))) ++at_;
    if (start == at_) {
      return Error(at_ < text_.size() ? "expected a number at '" + text_.substr(at_) + "'"
                                      : "expected a number at the end");
    }
    return std::stoll(text_.substr(start, at_ - start));
  }

  void SkipSpace() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  Status Error(const std::string& what) const {
    return Status::Error("$(eval " + text_ + "): " + what);
  }

  const std::string& text_;
  size_t at_ = 0;
};

std::vector<std::string> SplitWords(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

// Expands one substitution body (already free of nested substitutions).
Result<std::string> Expand(const std::string& body, const SubstitutionContext& context) {
  const std::vector<std::string> words = SplitWords(body);
  const std::string kind = words.empty() ? "" : words[0];
  const std::string whole = "$(" + body + ")";
  if (kind == "arg") {
    if (words.size() != 2) return Status::Error(whole + ": expected $(arg NAME)");
    if (context.arguments) {
      auto it = context.arguments->find(words[1]);
      if (it != context.arguments->end()) return it->second;
    }
    return Status::Error(whole + ": no launch argument '" + words[1] + "' (declare it under " +
                         "'arguments:')");
  }
  if (kind == "env") {
    if (words.size() < 2 || words.size() > 3) {
      return Status::Error(whole + ": expected $(env NAME [DEFAULT])");
    }
    std::optional<std::string> value;
    if (context.getenv) {
      value = context.getenv(words[1]);
    } else if (const char* raw = std::getenv(words[1].c_str())) {
      value = raw;
    }
    if (value) return *value;
    if (words.size() == 3) return words[2];
    return Status::Error(whole + ": environment variable " + words[1] + " is not set");
  }
  if (kind == "dir") {
    if (words.size() != 1) return Status::Error(whole + ": $(dir) takes no argument");
    return context.dir;
  }
  if (kind == "robot" || kind == "index") {
    if (words.size() != 1) return Status::Error(whole + ": takes no argument");
    if (!context.robot || !context.index) {
      return Status::Error(whole + ": only valid inside 'robot_template:'");
    }
    return kind == "robot" ? *context.robot : std::to_string(*context.index);
  }
  if (kind == "run_dir") {
    if (words.size() != 1) return Status::Error(whole + ": $(run_dir) takes no argument");
    if (context.run_dir.empty()) return Status::Error(whole + ": no run folder (not launching)");
    return context.run_dir;
  }
  if (kind == "team") {
    if (words.size() != 1) return Status::Error(whole + ": $(team) takes no argument");
    if (!context.team) return Status::Error(whole + ": the file has no 'robots: N'");
    return *context.team;
  }
  if (kind == "word") {
    char* end = nullptr;
    const long n = words.size() >= 2 ? std::strtol(words[1].c_str(), &end, 10) : 0;
    if (words.size() < 2 || *end != '\0' || n < 1) {
      return Status::Error(whole + ": expected $(word N TEXT) with N >= 1");
    }
    if (static_cast<size_t>(n) + 1 >= words.size()) {
      return Status::Error(whole + ": TEXT has fewer than " + words[1] + " words");
    }
    return words[static_cast<size_t>(n) + 1];
  }
  if (kind == "eval") {
    Result<long long> value = EvaluateIntegerExpression(body.substr(body.find("eval") + 4));
    if (!value.ok()) return value.status();
    return std::to_string(value.value());
  }
  return Status::Error(whole + ": unknown substitution '" + kind +
                       "' (known: arg, env, dir, robot, index, team, run_dir, word, eval)");
}

}  // namespace

Result<long long> EvaluateIntegerExpression(const std::string& expression) {
  return ExpressionParser(expression).Parse();
}

Result<std::string> Substitute(const std::string& text, const SubstitutionContext& context) {
  // A stack of partial outputs: each "$(" opens a level, the ")" that balances it closes it
  // (plain parentheses inside, as in $(eval (1 + 2) * 3), are counted per level).
  struct Level {
    std::string text;
    int open_parentheses = 0;
  };
  std::vector<Level> levels(1);
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    Level& level = levels.back();
    if (c == '$' && i + 1 < text.size() && text[i + 1] == '$') {
      level.text += '$';
      ++i;
    } else if (c == '$' && i + 1 < text.size() && text[i + 1] == '(') {
      levels.emplace_back();
      ++i;
    } else if (c == '(' && levels.size() > 1) {
      ++level.open_parentheses;
      level.text += c;
    } else if (c == ')' && levels.size() > 1 && level.open_parentheses > 0) {
      --level.open_parentheses;
      level.text += c;
    } else if (c == ')' && levels.size() > 1) {
      Result<std::string> expanded = Expand(level.text, context);
      if (!expanded.ok()) return expanded;
      levels.pop_back();
      levels.back().text += expanded.value();
    } else {
      level.text += c;
    }
  }
  if (levels.size() > 1) return Status::Error("'" + text + "': unclosed '$('");
  return levels[0].text;
}

}  // namespace saviour::launch
