#include "expression.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>
#include <system_error>

namespace usph::host {

ExpressionError::ExpressionError(int column, const std::string& message)
    : std::runtime_error(message), column_(column) {}

namespace {

enum class Kind { number, name, plus, minus, star, slash, caret, lparen, rparen, comma, end };

struct Token {
  Kind kind;
  std::string_view text;  // into the expression's text; empty for Kind::end
  int column;             // 1-based
  double value = 0.0;     // for Kind::number
};

// How an error names a token: quoted, or "end of expression".
std::string describe(const Token& t) {
  return t.kind == Kind::end ? std::string("end of expression") : "'" + std::string(t.text) + "'";
}

// A number is the longest run of digits and dots, with an exponent if an 'e' follows; from_chars (locale-free) must
// then take all of it, so that "1.2.3" and "1e" are refused whole rather than split into two tokens.
Token lex_number(std::string_view s, size_t& i) {
  const size_t start = i;
  auto digit = [&](size_t k) { return k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])); };
  while (digit(i) || (i < s.size() && s[i] == '.')) ++i;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    while (digit(i)) ++i;
  }
  Token t{Kind::number, s.substr(start, i - start), static_cast<int>(start) + 1};
  const auto [end, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), t.value);
  if (ec == std::errc::result_out_of_range)
    throw ExpressionError(t.column, "number '" + std::string(t.text) + "' is out of range");
  if (ec != std::errc() || end != t.text.data() + t.text.size())
    throw ExpressionError(t.column, "malformed number '" + std::string(t.text) + "'");
  return t;
}

Token lex_name(std::string_view s, size_t& i) {
  const size_t start = i;
  while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
  return {Kind::name, s.substr(start, i - start), static_cast<int>(start) + 1};
}

Kind operator_kind(char c) {
  switch (c) {
    case '+': return Kind::plus;
    case '-': return Kind::minus;
    case '*': return Kind::star;
    case '/': return Kind::slash;
    case '^': return Kind::caret;
    case '(': return Kind::lparen;
    case ')': return Kind::rparen;
    case ',': return Kind::comma;
    default: return Kind::end;
  }
}

// A byte outside printable ASCII is shown by value: quoting half of a UTF-8 sequence (say, of a pasted '−') would
// print garbage.
[[noreturn]] void unexpected_character(char c, int column) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) throw ExpressionError(column, std::string("unexpected character '") + c + "'");
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", u);
  throw ExpressionError(column, std::string("unexpected byte ") + hex + " (expressions are plain ASCII)");
}

// The whole text as tokens, ending with one Kind::end at column length + 1.
std::vector<Token> lex(std::string_view s) {
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    const auto u = static_cast<unsigned char>(c);
    if (std::isspace(u)) {
      ++i;
    } else if (std::isdigit(u) || c == '.') {
      tokens.push_back(lex_number(s, i));
    } else if (std::isalpha(u) || c == '_') {
      tokens.push_back(lex_name(s, i));
    } else if (const Kind k = operator_kind(c); k != Kind::end) {
      tokens.push_back({k, s.substr(i, 1), static_cast<int>(i) + 1});
      ++i;
    } else {
      unexpected_character(c, static_cast<int>(i) + 1);
    }
  }
  tokens.push_back({Kind::end, {}, static_cast<int>(s.size()) + 1});
  return tokens;
}

}  // namespace

struct Expression::Parser {
  struct Function {
    std::string_view name;
    Op op;
  };
  static constexpr std::array<Function, 9> functions{{{"sin", Op::sin},
                                                      {"cos", Op::cos},
                                                      {"tan", Op::tan},
                                                      {"sinh", Op::sinh},
                                                      {"cosh", Op::cosh},
                                                      {"tanh", Op::tanh},
                                                      {"exp", Op::exp},
                                                      {"sqrt", Op::sqrt},
                                                      {"abs", Op::abs}}};

  explicit Parser(const std::vector<Token>& t) : tokens(t) {}

  const std::vector<Token>& tokens;
  size_t pos = 0;
  int nesting = 0;  // open parentheses, signs and powers around the current token
  int stack = 0;  // values on evaluate()'s stack after the code so far
  std::vector<Instruction> code;

  const Token& peek() const { return tokens[pos]; }
  const Token& next() { return tokens[pos == tokens.size() - 1 ? pos : pos++]; }

  static std::string function_list() {
    std::string list;
    for (const auto& f : functions) list += (list.empty() ? "" : ", ") + std::string(f.name);
    return list;
  }

  // Counts the stack as evaluate() will, so that evaluate() can use a fixed array without checks.
  void emit(Op op, const Token& at, double value = 0.0) {
    if (op == Op::constant || op == Op::x || op == Op::y || op == Op::z || op == Op::t) ++stack;
    if (op == Op::add || op == Op::sub || op == Op::mul || op == Op::div || op == Op::pow) --stack;
    if (stack > max_stack)
      throw ExpressionError(at.column, "expression too complex (more than " + std::to_string(max_stack) +
                                           " values at once)");
    code.push_back({op, value});
  }

  // Every cycle of the parser's recursion opens one Level, so bounding them bounds the recursion.
  struct Level {
    Parser& parser;
    Level(Parser& p, const Token& at) : parser(p) {
      if (++parser.nesting > max_nesting)
        throw ExpressionError(at.column, "expression nested too deeply (more than " + std::to_string(max_nesting) +
                                             " levels of parentheses, signs and powers)");
    }
    ~Level() { --parser.nesting; }
  };

  void close_parenthesis(const Token& open) {
    if (peek().kind != Kind::rparen)
      throw ExpressionError(peek().column, "missing ')' to close the '(' at column " + std::to_string(open.column));
    next();
  }

  // sum := product (('+' | '-') product)*
  void sum() {
    product();
    while (peek().kind == Kind::plus || peek().kind == Kind::minus) {
      const Token& op = next();
      product();
      emit(op.kind == Kind::plus ? Op::add : Op::sub, op);
    }
  }

  // product := signed (('*' | '/') signed)*
  void product() {
    signed_power();
    while (peek().kind == Kind::star || peek().kind == Kind::slash) {
      const Token& op = next();
      signed_power();
      emit(op.kind == Kind::star ? Op::mul : Op::div, op);
    }
  }

  // signed := ('+' | '-') signed | power
  void signed_power() {
    if (peek().kind != Kind::minus && peek().kind != Kind::plus) return power();
    const Token& op = next();
    const Level level(*this, op);
    signed_power();
    if (op.kind == Kind::minus) emit(Op::neg, op);
  }

  // power := primary ('^' signed)?: right-associative, and the exponent may carry a sign (2^-1).
  void power() {
    primary();
    if (peek().kind == Kind::caret) {
      const Token& op = next();
      const Level level(*this, op);
      signed_power();
      emit(Op::pow, op);
    }
  }

  // primary := number | variable | 'pi' | function '(' sum ')' | '(' sum ')'
  void primary() {
    const Token& t = next();
    if (t.kind == Kind::number) return emit(Op::constant, t, t.value);
    if (t.kind == Kind::name) return name(t);
    if (t.kind == Kind::lparen) {
      const Level level(*this, t);
      sum();
      return close_parenthesis(t);
    }
    throw ExpressionError(t.column, "expected a number, a name or '(', got " + describe(t));
  }

  void name(const Token& t) {
    if (t.text == "x") return emit(Op::x, t);
    if (t.text == "y") return emit(Op::y, t);
    if (t.text == "z") return emit(Op::z, t);
    if (t.text == "t") return emit(Op::t, t);
    if (t.text == "pi") return emit(Op::constant, t, std::numbers::pi);
    for (const auto& f : functions)
      if (t.text == f.name) return call(t, f);
    if (peek().kind == Kind::lparen)
      throw ExpressionError(t.column, "unknown function '" + std::string(t.text) + "' (expected one of: " +
                                          function_list() + ")");
    throw ExpressionError(t.column, "unknown name '" + std::string(t.text) +
                                        "' (expected x, y, z, t, pi or one of the functions " + function_list() + ")");
  }

  void call(const Token& t, const Function& f) {
    if (peek().kind != Kind::lparen)
      throw ExpressionError(t.column, "function '" + std::string(f.name) + "' needs its argument in parentheses");
    const Token& open = next();
    const Level level(*this, open);
    sum();
    if (peek().kind == Kind::comma)
      throw ExpressionError(peek().column, "function '" + std::string(f.name) + "' takes one argument");
    close_parenthesis(open);
    emit(f.op, t);
  }

  // The whole text: one sum, then nothing.
  void expression() {
    if (peek().kind == Kind::end) throw ExpressionError(peek().column, "empty expression");
    sum();
    const Token& t = peek();
    if (t.kind == Kind::rparen) throw ExpressionError(t.column, "unexpected ')'");
    if (t.kind != Kind::end)
      throw ExpressionError(t.column, "unexpected " + describe(t) + " after a complete expression");
  }
};

Expression Expression::parse(const std::string& text) {
  const std::vector<Token> tokens = lex(text);
  Parser parser(tokens);
  parser.expression();
  return Expression(text, std::move(parser.code));
}

double Expression::evaluate(double x, double y, double z, double t) const {
  // parse() proved that the code never holds more than max_stack values, and that it leaves exactly one.
  std::array<double, max_stack> s;
  int n = 0;
  for (const Instruction& i : code_) {
    switch (i.op) {
      case Op::constant: s[n++] = i.value; break;
      case Op::x: s[n++] = x; break;
      case Op::y: s[n++] = y; break;
      case Op::z: s[n++] = z; break;
      case Op::t: s[n++] = t; break;
      case Op::neg: s[n - 1] = -s[n - 1]; break;
      case Op::add: --n, s[n - 1] += s[n]; break;
      case Op::sub: --n, s[n - 1] -= s[n]; break;
      case Op::mul: --n, s[n - 1] *= s[n]; break;
      case Op::div: --n, s[n - 1] /= s[n]; break;
      case Op::pow: --n, s[n - 1] = std::pow(s[n - 1], s[n]); break;
      case Op::sin: s[n - 1] = std::sin(s[n - 1]); break;
      case Op::cos: s[n - 1] = std::cos(s[n - 1]); break;
      case Op::tan: s[n - 1] = std::tan(s[n - 1]); break;
      case Op::sinh: s[n - 1] = std::sinh(s[n - 1]); break;
      case Op::cosh: s[n - 1] = std::cosh(s[n - 1]); break;
      case Op::tanh: s[n - 1] = std::tanh(s[n - 1]); break;
      case Op::exp: s[n - 1] = std::exp(s[n - 1]); break;
      case Op::sqrt: s[n - 1] = std::sqrt(s[n - 1]); break;
      case Op::abs: s[n - 1] = std::abs(s[n - 1]); break;
    }
  }
  return s[0];
}

bool Expression::uses(char variable) const {
  const Op wanted = variable == 'x'   ? Op::x
                   : variable == 'y' ? Op::y
                   : variable == 'z' ? Op::z
                   : variable == 't' ? Op::t
                                     : Op::constant;
  if (wanted == Op::constant) return false;
  for (const Instruction& i : code_)
    if (i.op == wanted) return true;
  return false;
}

}  // namespace usph::host
