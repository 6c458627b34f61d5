// DTIJson.h: a small, strict JSON parser and writer for the .trx header (header.json); VTK-free.
//
// Strict RFC 8259: one value, no comments, no trailing commas, no NaN/Infinity, strings with
// valid escapes (\uXXXX pairs become UTF-8). Numbers are doubles; an integer literal up to 2^53
// in magnitude is exact (strtod rounds correctly, and every such integer is a double), and
// IsInteger() says when a number is one. Limits keep a hostile header from costing more than
// its own size: nesting depth (64) and the text's length (the caller's limit). Object members
// keep the file's order (the .trx header is shown to the user in that order); a repeated key
// is an error, since which one a reader takes differs between libraries.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dti
{
namespace json
{
struct Value
{
  enum class Kind : unsigned char
  {
    Null,
    Bool,
    Number,
    String,
    Array,
    Object
  };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = 0.0;
  bool integral = false; ///< Number: written as an integer of magnitude <= 2^53 (exact)
  std::string text;                                  ///< String
  std::vector<Value> items;                          ///< Array
  std::vector<std::pair<std::string, Value>> members; ///< Object, in the file's order

  bool IsNumber() const { return this->kind == Kind::Number; }
  /// A number written as an integer (no fraction, no exponent) of magnitude <= 2^53: exact
  /// as a double. 9007199254740993 is not (it reads as 2^53), nor is 3.0.
  bool IsInteger() const;
  /// The member `key` of an object, or null when absent (or not an object).
  const Value* Find(const std::string& key) const;
};

struct ParseLimits
{
  std::size_t maxBytes = 1 << 20; ///< longer texts are refused before parsing
  int maxDepth = 64;
};

/// Parses `size` bytes as exactly one JSON value (white space around it allowed). False with
/// `error` saying what is wrong and where ("at byte 17: expected ':' after an object key").
bool Parse(const char* text, std::size_t size, Value& out, std::string& error,
  const ParseLimits& limits = {});

/// Compact JSON text of `value`; integers as integers, other numbers with 17 significant digits
/// (read back to the same double). Non-finite numbers are written as null (JSON has none).
std::string Write(const Value& value);

/// Helpers to build values.
Value Number(double value);
Value String(const std::string& text);
Value Array(std::vector<Value> items);
} // namespace json
} // namespace dti
