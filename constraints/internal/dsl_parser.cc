#include "constraints/internal/dsl_parser.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

namespace ccert::constraints::internal {
namespace {

enum class Tok { kNumber, kIdent, kPunct, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  int begin = 0, end = 0;
  std::string text;  // identifier or punctuation ("<=", "(", …)
  double number = 0.0;
};

std::string Describe(const Token& t) {
  if (t.kind == Tok::kEnd) return "end of expression";
  return "`" + t.text + "`";
}

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Returns false (with errors) on a lexical error.
bool Lex(std::string_view s, std::vector<Token>* tokens, std::vector<SyntaxError>* errors) {
  bool ok = true;
  const int n = static_cast<int>(s.size());
  int i = 0;
  while (i < n) {
    const char c = s[static_cast<size_t>(i)];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
      continue;
    }
    Token t;
    t.begin = i;
    if (IsDigit(c) || (c == '.' && i + 1 < n && IsDigit(s[static_cast<size_t>(i + 1)]))) {
      int j = i;
      while (j < n && IsDigit(s[static_cast<size_t>(j)])) ++j;
      if (j < n && s[static_cast<size_t>(j)] == '.') {
        ++j;
        while (j < n && IsDigit(s[static_cast<size_t>(j)])) ++j;
      }
      if (j < n && (s[static_cast<size_t>(j)] == 'e' || s[static_cast<size_t>(j)] == 'E')) {
        int k = j + 1;
        if (k < n && (s[static_cast<size_t>(k)] == '+' || s[static_cast<size_t>(k)] == '-')) ++k;
        if (k < n && IsDigit(s[static_cast<size_t>(k)])) {
          while (k < n && IsDigit(s[static_cast<size_t>(k)])) ++k;
          j = k;
        }
      }
      t.kind = Tok::kNumber;
      t.end = j;
      t.text = std::string(s.substr(static_cast<size_t>(i), static_cast<size_t>(j - i)));
      double value = 0.0;
      const auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), value);
      if (ec != std::errc() || ptr != t.text.data() + t.text.size() || !std::isfinite(value)) {
        errors->push_back({i, "number `" + t.text + "` is not finite; expected a finite number"});
        ok = false;
      }
      t.number = value;
      i = j;
    } else if (IsIdentStart(c)) {
      int j = i;
      while (j < n && IsIdentChar(s[static_cast<size_t>(j)])) ++j;
      t.kind = Tok::kIdent;
      t.end = j;
      t.text = std::string(s.substr(static_cast<size_t>(i), static_cast<size_t>(j - i)));
      i = j;
    } else if ((c == '<' || c == '>' || c == '=' || c == '!') && i + 1 < n &&
               s[static_cast<size_t>(i + 1)] == '=') {
      t.kind = Tok::kPunct;
      t.end = i + 2;
      t.text = std::string(s.substr(static_cast<size_t>(i), 2));
      i += 2;
    } else if (std::string_view("+-*/^()[],;=<>").find(c) != std::string_view::npos) {
      t.kind = Tok::kPunct;
      t.end = i + 1;
      t.text = std::string(1, c);
      ++i;
    } else {
      const unsigned char uc = static_cast<unsigned char>(c);
      std::string shown = uc >= 0x20 && uc < 0x7f ? std::string(1, c) : "\\x";
      if (shown == "\\x") {
        const char* hex = "0123456789abcdef";
        shown += hex[uc >> 4];
        shown += hex[uc & 15];
      }
      errors->push_back({i, "unexpected character `" + shown + "`; expected an expression"});
      ok = false;
      ++i;
      continue;
    }
    tokens->push_back(std::move(t));
  }
  Token end;
  end.kind = Tok::kEnd;
  end.begin = end.end = n;
  tokens->push_back(end);
  return ok;
}

class Parser {
 public:
  Parser(const std::vector<Token>& tokens, std::vector<SyntaxError>* errors)
      : tokens_(tokens), errors_(errors) {}

  bool ParseAll(Inequality* out) {
    bool ok = true;
    while (true) {
      const size_t statement_start = pos_;
      failed_ = false;
      if (ParseStatement(out)) return ok;
      if (!failed_) continue;  // a `let` statement
      ok = false;
      // Resynchronise after the next `;` (or give up at the end).
      if (pos_ == statement_start && Peek().kind != Tok::kEnd) Next();
      while (Peek().kind != Tok::kEnd && !IsPunct(";")) Next();
      if (Peek().kind == Tok::kEnd) return false;
      Next();
    }
  }

 private:
  // Returns true when the final inequality was parsed; false with failed_ on an error, or
  // false without failed_ after a `let` statement.
  bool ParseStatement(Inequality* out) {
    if (Peek().kind == Tok::kIdent && Peek().text == "let") {
      Let let;
      Next();
      if (Peek().kind != Tok::kIdent) return Fail(Peek(), "expected a name after `let`");
      let.name = Peek().text;
      let.name_begin = Peek().begin;
      Next();
      if (!IsPunct("=")) return Fail(Peek(), "expected `=` after `let " + let.name + "`");
      Next();
      let.value = ParseExpr(0);
      if (!let.value) return false;
      if (!IsPunct(";"))
        return Fail(Peek(), "expected `;` after the value of `let " + let.name + "`");
      Next();
      out->lets.push_back(std::move(let));
      return false;
    }
    out->lhs = ParseExpr(0);
    if (!out->lhs) return false;
    if (!(IsPunct("<=") || IsPunct(">="))) {
      return Fail(Peek(), "expected `<=` or `>=` after the left-hand side");
    }
    out->less_equal = Peek().text == "<=";
    out->comparison_offset = Peek().begin;
    Next();
    out->rhs = ParseExpr(0);
    if (!out->rhs) return false;
    if (Peek().kind != Tok::kEnd) {
      if (IsPunct("<=") || IsPunct(">="))
        return Fail(Peek(), "expected end of expression (one comparison per constraint)");
      return Fail(Peek(), "expected an operator or end of expression");
    }
    return true;
  }

  const Token& Peek() const { return tokens_[pos_]; }
  void Next() {
    if (tokens_[pos_].kind != Tok::kEnd) ++pos_;
  }
  bool IsPunct(const char* p) const { return Peek().kind == Tok::kPunct && Peek().text == p; }

  // Records the error and returns false (so `return Fail(...)` works for bool).
  bool Fail(const Token& at, const std::string& expected) {
    errors_->push_back({at.begin, expected + ", got " + Describe(at)});
    failed_ = true;
    return false;
  }

  struct DepthGuard {
    DepthGuard(Parser* p, const Token& at) : parser(p) {
      if (++parser->depth_ > kMaxNesting) {
        parser->errors_->push_back({at.begin, "expression nested too deeply; expected at most " +
                                                  std::to_string(kMaxNesting) + " levels"});
        parser->failed_ = true;
        too_deep = true;
      }
    }
    ~DepthGuard() { --parser->depth_; }
    Parser* parser;
    bool too_deep = false;
  };

  // Sets node's depth from its arguments; null (and an error) beyond kMaxAstDepth.
  std::unique_ptr<Ast> Deepen(std::unique_ptr<Ast> node) {
    for (const auto& arg : node->args) node->depth = std::max(node->depth, arg->depth + 1);
    if (node->depth <= kMaxAstDepth) return node;
    errors_->push_back({node->begin, "expression too deep: more than " +
                                         std::to_string(kMaxAstDepth) +
                                         " nested operations (a sum or product of N terms is N "
                                         "levels); simplify it"});
    failed_ = true;
    return nullptr;
  }

  std::unique_ptr<Ast> Binary(char op, std::unique_ptr<Ast> l, std::unique_ptr<Ast> r) {
    if (!r) return nullptr;
    auto node = std::make_unique<Ast>();
    node->kind = Ast::Kind::kBinary;
    node->op = op;
    node->begin = l->begin;
    node->end = r->end;
    node->args.push_back(std::move(l));
    node->args.push_back(std::move(r));
    return Deepen(std::move(node));
  }

  // level 0: + -, level 1: * /
  std::unique_ptr<Ast> ParseExpr(int level) {
    if (level == 0) {
      auto left = ParseExpr(1);
      while (left && (IsPunct("+") || IsPunct("-"))) {
        const char op = Peek().text[0];
        Next();
        left = Binary(op, std::move(left), ParseExpr(1));
      }
      return left;
    }
    auto left = ParseUnary();
    while (left && (IsPunct("*") || IsPunct("/"))) {
      const char op = Peek().text[0];
      Next();
      left = Binary(op, std::move(left), ParseUnary());
    }
    return left;
  }

  std::unique_ptr<Ast> ParseUnary() {
    DepthGuard guard(this, Peek());
    if (guard.too_deep) return nullptr;
    if (IsPunct("-")) {
      const int begin = Peek().begin;
      Next();
      auto node = std::make_unique<Ast>();
      node->kind = Ast::Kind::kNeg;
      node->begin = begin;
      auto operand = ParseUnary();
      if (!operand) return nullptr;
      node->end = operand->end;
      node->args.push_back(std::move(operand));
      return Deepen(std::move(node));
    }
    auto base = ParsePrimary();
    if (!base) return nullptr;
    if (IsPunct("^")) {
      Next();
      bool negative = false;
      if (IsPunct("-")) {
        negative = true;
        Next();
      }
      const Token& e = Peek();
      if (e.kind != Tok::kNumber || e.number != std::floor(e.number) || e.number > 64) {
        Fail(e, "expected an integer exponent between -64 and 64 after `^`");
        return nullptr;
      }
      auto node = std::make_unique<Ast>();
      node->kind = Ast::Kind::kPow;
      node->begin = base->begin;
      node->end = e.end;
      node->exponent = static_cast<int>(e.number) * (negative ? -1 : 1);
      node->args.push_back(std::move(base));
      Next();
      if (IsPunct("^")) {
        Fail(Peek(), "expected an operator other than a second `^` (write parentheses)");
        return nullptr;
      }
      return Deepen(std::move(node));
    }
    return base;
  }

  std::unique_ptr<Ast> ParsePrimary() {
    const Token& t = Peek();
    auto node = std::make_unique<Ast>();
    node->begin = t.begin;
    if (t.kind == Tok::kNumber) {
      node->kind = Ast::Kind::kNumber;
      node->number = t.number;
      node->end = t.end;
      Next();
      return node;
    }
    if (IsPunct("(")) {
      Next();
      auto inner = ParseExpr(0);
      if (!inner) return nullptr;
      if (!IsPunct(")")) {
        Fail(Peek(), "expected `)`");
        return nullptr;
      }
      inner->begin = t.begin;  // include the parentheses in the sub-expression's text
      inner->end = Peek().end;
      Next();
      return inner;
    }
    if (t.kind != Tok::kIdent || t.text == "let") {
      Fail(t, "expected an expression");
      return nullptr;
    }
    node->name = t.text;
    node->name_end = t.end;
    node->end = t.end;
    Next();
    if (IsPunct("[")) {
      node->kind = Ast::Kind::kIndexed;
      Next();
      const Token& index = Peek();
      auto arg = std::make_unique<Ast>();
      arg->begin = index.begin;
      arg->end = index.end;
      if (index.kind == Tok::kNumber) {
        arg->kind = Ast::Kind::kNumber;
        arg->number = index.number;
      } else if (index.kind == Tok::kIdent) {
        arg->kind = Ast::Kind::kName;
        arg->name = index.text;
      } else {
        Fail(index, "expected a joint index (an integer, a joint name or `j`)");
        return nullptr;
      }
      Next();
      if (!IsPunct("]")) {
        Fail(Peek(), "expected `]` after the joint index");
        return nullptr;
      }
      node->end = Peek().end;
      Next();
      node->args.push_back(std::move(arg));
      return Deepen(std::move(node));
    }
    if (IsPunct("(")) {
      node->kind = Ast::Kind::kCall;
      Next();
      if (!IsPunct(")")) {
        while (true) {
          auto arg = ParseExpr(0);
          if (!arg) return nullptr;
          node->args.push_back(std::move(arg));
          if (IsPunct(",")) {
            Next();
            continue;
          }
          if (!IsPunct(")")) {
            Fail(Peek(), "expected `,` or `)` in the arguments of `" + node->name + "`");
            return nullptr;
          }
          break;
        }
      }
      node->end = Peek().end;
      Next();
      return Deepen(std::move(node));
    }
    node->kind = Ast::Kind::kName;
    return node;
  }

  const std::vector<Token>& tokens_;
  std::vector<SyntaxError>* errors_;
  size_t pos_ = 0;
  int depth_ = 0;
  bool failed_ = false;
};

}  // namespace

bool ParseInequality(std::string_view text, Inequality* out, std::vector<SyntaxError>* errors) {
  std::vector<Token> tokens;
  if (!Lex(text, &tokens, errors)) return false;
  Parser parser(tokens, errors);
  return parser.ParseAll(out);
}

}  // namespace ccert::constraints::internal
