// Scene expressions: values against hand-computed results (precedence, associativity, signs, functions, numbers),
// the variables, and every parse error with its exact message and column.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "expression.hpp"

using usph::host::Expression;
using usph::host::ExpressionError;

namespace {

// Relative 1e-15 (absolute near zero): the evaluator does what the C library does, one operation at a time.
void expect_value(const std::string& text, double expected, double x = 0.0, double y = 0.0, double z = 0.0) {
  SCOPED_TRACE(text);
  const double got = Expression::parse(text).evaluate(x, y, z);
  EXPECT_LE(std::abs(got - expected), 1e-15 * std::max(std::abs(expected), 1.0)) << got << " vs " << expected;
}

void expect_error(const std::string& text, int column, const std::string& message) {
  SCOPED_TRACE(text);
  try {
    Expression::parse(text);
    ADD_FAILURE() << "parsed without error";
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.what(), message);
    EXPECT_EQ(e.column(), column);
  }
}

const std::string functions = "sin, cos, tan, sinh, cosh, tanh, exp, sqrt, abs";

}  // namespace

TEST(Expression, ProductsBindTighterThanSums) {
  expect_value("1+2*3", 7.0);
  expect_value("1-6/3", -1.0);
  expect_value("(1+2)*3", 9.0);
  expect_value("8/4/2", 1.0);  // left-associative
  expect_value("1-2-3", -4.0);
}

TEST(Expression, PowerIsRightAssociativeAndTighterThanUnaryMinus) {
  expect_value("2^3^2", 512.0);
  expect_value("-2^2", -4.0);
  expect_value("(-2)^2", 4.0);
  expect_value("2^-1", 0.5);
  expect_value("2*3^2", 18.0);
  expect_value("-x^2", -9.0, 3.0);
}

TEST(Expression, UnarySignsCombine) {
  expect_value("2*-3", -6.0);
  expect_value("+5", 5.0);
  expect_value("--5", 5.0);
  expect_value("-+-5", 5.0);
  expect_value("3 - -2", 5.0);
}

TEST(Expression, FunctionsAndPi) {
  expect_value("pi", 3.141592653589793);
  expect_value("sin(pi*x)", 0.7071067811865476, 0.25);
  expect_value("cos(0)", 1.0);
  expect_value("tan(pi/4)", 1.0);
  expect_value("exp(1)", 2.718281828459045);
  expect_value("sqrt(2)", 1.4142135623730951);
  expect_value("abs(-3.5)", 3.5);
  expect_value("sinh(1)", 1.1752011936438014);
  expect_value("cosh(1)", 1.5430806348152437);
  expect_value("tanh(1)", 0.7615941559557649);
  expect_value("sqrt(abs(-16))", 4.0);
  expect_value("exp(sqrt(4)) * cos(pi)", -7.38905609893065);
}

TEST(Expression, NumbersInEveryForm) {
  expect_value("1", 1.0);
  expect_value("2.5", 2.5);
  expect_value(".5", 0.5);
  expect_value("3.", 3.0);
  expect_value("1e-3", 1e-3);
  expect_value("2.5E+2", 250.0);
  expect_value("1e3*x", 500.0, 0.5);
}

TEST(Expression, WhitespaceIsIgnored) {
  expect_value(" \t1 +\n2 * ( 3 ) ", 7.0);
  expect_value("sin ( x )", std::sin(0.3), 0.3);
}

TEST(Expression, VariablesAreTheGivenPosition) {
  expect_value("x", 1.5, 1.5, -2.0, 7.0);
  expect_value("y", -2.0, 1.5, -2.0, 7.0);
  expect_value("z", 7.0, 1.5, -2.0, 7.0);
  expect_value("x + 10*y + 100*z", 681.5, 1.5, -2.0, 7.0);
}

TEST(Expression, KeepsItsTextAndSaysWhichVariablesItUses) {
  const Expression e = Expression::parse("0.1 * sin(pi*x) + y");
  EXPECT_EQ(e.text(), "0.1 * sin(pi*x) + y");
  EXPECT_TRUE(e.uses('x'));
  EXPECT_TRUE(e.uses('y'));
  EXPECT_FALSE(e.uses('z'));
  EXPECT_FALSE(e.uses('p'));  // pi is a constant, not a variable
  EXPECT_FALSE(Expression::parse("2").uses('x'));
}

TEST(Expression, EvaluatesIdenticallyFromSeveralThreads) {
  const Expression e = Expression::parse("sin(pi*x) * exp(-y^2) + sqrt(abs(z))");
  auto run = [&](std::vector<double>& out) {
    for (int i = 0; i < 20000; ++i) out.push_back(e.evaluate(1e-4 * i, 2e-4 * i, -3e-4 * i));
  };
  std::vector<double> a, b, serial;
  std::thread ta(run, std::ref(a)), tb(run, std::ref(b));
  ta.join();
  tb.join();
  run(serial);
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

TEST(ExpressionError, UnknownNameListsWhatExists) {
  expect_error("2*foo", 3, "unknown name 'foo' (expected x, y, z, t, pi or one of the functions " + functions + ")");
  expect_error("X", 1, "unknown name 'X' (expected x, y, z, t, pi or one of the functions " + functions + ")");
}

TEST(ExpressionError, UnknownFunctionListsTheFunctions) {
  expect_error("x + foo(2)", 5, "unknown function 'foo' (expected one of: " + functions + ")");
  expect_error("log(x)", 1, "unknown function 'log' (expected one of: " + functions + ")");
}

TEST(ExpressionError, UnexpectedCharacter) {
  expect_error("x # 2", 3, "unexpected character '#'");
  expect_error("x = 2", 3, "unexpected character '='");
  expect_error("2 \xE2\x88\x92 x", 3, "unexpected byte 0xE2 (expressions are plain ASCII)");  // a pasted U+2212 minus
}

TEST(ExpressionError, MissingOperand) {
  expect_error("x +", 4, "expected a number, a name or '(', got end of expression");
  expect_error("2*)", 3, "expected a number, a name or '(', got ')'");
  expect_error("()", 2, "expected a number, a name or '(', got ')'");
  expect_error("2 * * 3", 5, "expected a number, a name or '(', got '*'");
  expect_error("^2", 1, "expected a number, a name or '(', got '^'");
}

TEST(ExpressionError, MissingCloseParenthesisNamesItsOpening) {
  expect_error("(x + 1", 7, "missing ')' to close the '(' at column 1");
  expect_error("2*(x+(y)", 9, "missing ')' to close the '(' at column 3");
  expect_error("sin(x", 6, "missing ')' to close the '(' at column 4");
  expect_error("(2 x)", 4, "missing ')' to close the '(' at column 1");
}

TEST(ExpressionError, TrailingTokens) {
  expect_error("x)", 2, "unexpected ')'");
  expect_error("x y", 3, "unexpected 'y' after a complete expression");
  expect_error("2x", 2, "unexpected 'x' after a complete expression");
  expect_error("x(2)", 2, "unexpected '(' after a complete expression");
  expect_error("1, 2", 2, "unexpected ',' after a complete expression");
}

TEST(ExpressionError, FunctionNeedsOneArgumentInParentheses) {
  expect_error("2*sin x", 3, "function 'sin' needs its argument in parentheses");
  expect_error("sqrt", 1, "function 'sqrt' needs its argument in parentheses");
  expect_error("sin(x, y)", 6, "function 'sin' takes one argument");
}

TEST(ExpressionError, EmptyExpression) {
  expect_error("", 1, "empty expression");
  expect_error("   ", 4, "empty expression");
}

TEST(ExpressionError, MalformedNumber) {
  expect_error("1e", 1, "malformed number '1e'");
  expect_error("x*1.2.3", 3, "malformed number '1.2.3'");
  expect_error("1e+", 1, "malformed number '1e+'");
  expect_error(". + 1", 1, "malformed number '.'");
  expect_error("2*1e999", 3, "number '1e999' is out of range");
}

TEST(ExpressionError, NestingIsBounded) {
  const int n = Expression::max_nesting;
  expect_value(std::string(n, '(') + "x" + std::string(n, ')'), 2.0, 2.0);
  expect_value(std::string(n, '-') + "x", 2.0, 2.0);  // an even count of minus signs
  expect_error(std::string(n + 1, '(') + "x" + std::string(n + 1, ')'), n + 1,
               "expression nested too deeply (more than 100 levels of parentheses, signs and powers)");
  expect_error(std::string(100000, '-') + "x", n + 1,
               "expression nested too deeply (more than 100 levels of parentheses, signs and powers)");
}

TEST(ExpressionError, StackIsBounded) {
  // Each "1+2*(" leaves two values waiting; 64 of them hold 128, and the 65th pair overflows at its first value.
  std::string text;
  for (int k = 0; k < 65; ++k) text += "1+2*(";
  expect_error(text + "x" + std::string(65, ')'), 5 * 64 + 1, "expression too complex (more than 128 values at once)");
  std::string fits;
  for (int k = 0; k < 63; ++k) fits += "1+2*(";
  expect_value(fits + "x" + std::string(63, ')'), -1.0, -1.0);  // 1 + 2*(-1) = -1 at every level
}
