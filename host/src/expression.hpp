// Arithmetic expressions in a scene file, in the variables x, y, z (a particle's initial position, m) and t (time, s,
// for kinematic motions): compiled once
// by a recursive-descent parser into postfix code, then evaluated per particle on a small fixed stack, with no
// allocation. Grammar: numbers (1, 2.5, 1e-3, .5), x y z t, pi, + - * / ^ (right-associative, binding tighter than
// unary minus: -x^2 = -(x^2), 2^-1 = 0.5), parentheses, unary + and -, and the one-argument functions
// sin cos tan sinh cosh tanh exp sqrt abs. Whitespace is ignored; no other names exist. No domain checks are made
// (sqrt(-1) is NaN, 1/0 is inf): the caller checks the result's finiteness where it matters.
//
// Thread-safety: an Expression is immutable after parse(); evaluate() may run from any number of threads at once.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace usph::host {

// A parse error; what() is the message alone, column() says where, so the caller can add file and line.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(int column, const std::string& message);
  int column() const { return column_; }  // 1-based, of the offending token's start; end of text: length + 1

 private:
  int column_;
};

class Expression {
 public:
  // Throws ExpressionError on bad input.
  static Expression parse(const std::string& text);

  double evaluate(double x, double y, double z, double t = 0.0) const;
  const std::string& text() const { return text_; }
  // Whether the variable 'x', 'y', 'z' or 't' appears in the text; false for any other character.
  bool uses(char variable) const;

  // Limits that parse() enforces: nesting of parentheses, unary signs and powers (the parser's recursion), and the
  // values held at once on evaluate()'s fixed stack.
  static constexpr int max_nesting = 100;
  static constexpr int max_stack = 128;

 private:
  // One instruction of the postfix code: push a constant or a variable, or replace the top value(s) by a result.
  enum class Op : std::uint8_t { constant, x, y, z, t, neg, add, sub, mul, div, pow, sin, cos, tan, sinh, cosh, tanh,
                                 exp, sqrt, abs };
  struct Instruction {
    Op op;
    double value = 0.0;  // for Op::constant
  };
  struct Parser;  // in expression.cpp

  Expression(std::string text, std::vector<Instruction> code) : text_(std::move(text)), code_(std::move(code)) {}

  std::string text_;
  std::vector<Instruction> code_;
};

}  // namespace usph::host
