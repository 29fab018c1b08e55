// Lexer and parser of the constraint DSL: text → syntax tree with byte offsets, so that
// diagnostics can point at the right column. No name is resolved here (see dsl_binder.h).
// Standard library only.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ccert::constraints::internal {

/// A syntax error at byte `offset` of the text.
struct SyntaxError {
  int offset = 0;
  std::string message;
};

struct Ast {
  enum class Kind {
    kNumber,   // number
    kName,     // name
    kIndexed,  // name[args[0]]; args[0] is kNumber or kName
    kCall,     // name(args...)
    kNeg,      // -args[0]
    kBinary,   // args[0] op args[1], op in + - * /
    kPow,      // args[0] ^ exponent
  };
  Kind kind = Kind::kNumber;
  int begin = 0, end = 0;  // byte range in the text
  int name_end = 0;        // end of `name` (for kIndexed, kCall)
  double number = 0.0;
  std::string name;
  char op = 0;
  int exponent = 0;
  std::vector<std::unique_ptr<Ast>> args;
  int depth = 1;  // longest path to a leaf (bounded by kMaxAstDepth while parsing)
};

/// The deepest syntax tree the parser builds (a sum or product of N terms is N levels deep):
/// every later pass recurses over the tree, so the bound is checked here, before any of them.
/// Equal to the binder's bound on the expanded tree (dsl_ir.h kMaxTreeDepth).
inline constexpr int kMaxAstDepth = 200;

struct Let {
  std::string name;
  int name_begin = 0;
  std::unique_ptr<Ast> value;
};

/// `let a = …; let b = …; lhs <= rhs` (or `>=`).
struct Inequality {
  std::vector<Let> lets;
  std::unique_ptr<Ast> lhs, rhs;
  bool less_equal = true;  // `<=`; false for `>=`
  int comparison_offset = 0;
};

/// Parses `text`. On success returns true; otherwise appends the errors (one per
/// `;`-separated statement at most) and returns false. Nesting deeper than kMaxNesting is
/// an error (never a stack overflow).
bool ParseInequality(std::string_view text, Inequality* out, std::vector<SyntaxError>* errors);

inline constexpr int kMaxNesting = 48;

}  // namespace ccert::constraints::internal
