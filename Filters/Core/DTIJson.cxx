// DTIJson.cxx: see DTIJson.h.
#include "DTIJson.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace dti
{
namespace json
{
namespace
{
class Parser
{
public:
  Parser(const char* text, std::size_t size, int maxDepth)
    : Text(text)
    , Size(size)
    , MaxDepth(maxDepth)
  {
  }

  bool Document(Value& out, std::string& error)
  {
    this->SkipSpace();
    if (!this->ParseValue(out, 0))
    {
      error = this->Error;
      return false;
    }
    this->SkipSpace();
    if (this->Pos != this->Size)
    {
      error = this->At("text after the end of the JSON value");
      return false;
    }
    return true;
  }

private:
  std::string At(const std::string& what) const
  {
    return "at byte " + std::to_string(this->Pos) + ": " + what;
  }
  bool Fail(const std::string& what)
  {
    if (this->Error.empty())
      this->Error = this->At(what);
    return false;
  }
  void SkipSpace()
  {
    while (this->Pos < this->Size)
    {
      const char c = this->Text[this->Pos];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
        break;
      ++this->Pos;
    }
  }
  bool Literal(const char* word)
  {
    const std::size_t n = std::strlen(word);
    if (this->Size - this->Pos < n || std::memcmp(this->Text + this->Pos, word, n) != 0)
      return this->Fail("expected a JSON value (object, array, string, number, true, false or null)");
    this->Pos += n;
    return true;
  }

  bool ParseValue(Value& out, int depth)
  {
    if (this->Pos >= this->Size)
      return this->Fail("unexpected end of the text, expected a value");
    switch (this->Text[this->Pos])
    {
      case '{':
        return this->ParseObject(out, depth + 1);
      case '[':
        return this->ParseArray(out, depth + 1);
      case '"':
        out.kind = Value::Kind::String;
        return this->ParseString(out.text);
      case 't':
        out.kind = Value::Kind::Bool;
        out.boolean = true;
        return this->Literal("true");
      case 'f':
        out.kind = Value::Kind::Bool;
        out.boolean = false;
        return this->Literal("false");
      case 'n':
        out.kind = Value::Kind::Null;
        return this->Literal("null");
      default:
        return this->ParseNumber(out);
    }
  }

  bool ParseObject(Value& out, int depth)
  {
    if (depth > this->MaxDepth)
      return this->Fail("nested deeper than " + std::to_string(this->MaxDepth) + " levels");
    out.kind = Value::Kind::Object;
    ++this->Pos; // '{'
    this->SkipSpace();
    if (this->Pos < this->Size && this->Text[this->Pos] == '}')
    {
      ++this->Pos;
      return true;
    }
    for (;;)
    {
      this->SkipSpace();
      if (this->Pos >= this->Size || this->Text[this->Pos] != '"')
        return this->Fail("expected a string key in an object");
      std::string key;
      if (!this->ParseString(key))
        return false;
      if (out.Find(key))
        return this->Fail("key \"" + key + "\" appears twice in one object");
      this->SkipSpace();
      if (this->Pos >= this->Size || this->Text[this->Pos] != ':')
        return this->Fail("expected ':' after an object key");
      ++this->Pos;
      this->SkipSpace();
      out.members.emplace_back(std::move(key), Value());
      if (!this->ParseValue(out.members.back().second, depth))
        return false;
      this->SkipSpace();
      if (this->Pos < this->Size && this->Text[this->Pos] == ',')
      {
        ++this->Pos;
        continue;
      }
      if (this->Pos < this->Size && this->Text[this->Pos] == '}')
      {
        ++this->Pos;
        return true;
      }
      return this->Fail("expected ',' or '}' in an object");
    }
  }

  bool ParseArray(Value& out, int depth)
  {
    if (depth > this->MaxDepth)
      return this->Fail("nested deeper than " + std::to_string(this->MaxDepth) + " levels");
    out.kind = Value::Kind::Array;
    ++this->Pos; // '['
    this->SkipSpace();
    if (this->Pos < this->Size && this->Text[this->Pos] == ']')
    {
      ++this->Pos;
      return true;
    }
    for (;;)
    {
      this->SkipSpace();
      out.items.emplace_back();
      if (!this->ParseValue(out.items.back(), depth))
        return false;
      this->SkipSpace();
      if (this->Pos < this->Size && this->Text[this->Pos] == ',')
      {
        ++this->Pos;
        continue;
      }
      if (this->Pos < this->Size && this->Text[this->Pos] == ']')
      {
        ++this->Pos;
        return true;
      }
      return this->Fail("expected ',' or ']' in an array");
    }
  }

  bool Hex4(unsigned& code)
  {
    if (this->Size - this->Pos < 4)
      return this->Fail("a \\u escape needs four hexadecimal digits");
    code = 0;
    for (int i = 0; i < 4; ++i)
    {
      const char c = this->Text[this->Pos++];
      code <<= 4;
      if (c >= '0' && c <= '9')
        code |= static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        code |= static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        code |= static_cast<unsigned>(c - 'A' + 10);
      else
        return this->Fail("a \\u escape needs four hexadecimal digits");
    }
    return true;
  }

  static void AppendUtf8(std::string& s, unsigned code)
  {
    if (code < 0x80)
      s += static_cast<char>(code);
    else if (code < 0x800)
    {
      s += static_cast<char>(0xC0 | (code >> 6));
      s += static_cast<char>(0x80 | (code & 0x3F));
    }
    else if (code < 0x10000)
    {
      s += static_cast<char>(0xE0 | (code >> 12));
      s += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (code & 0x3F));
    }
    else
    {
      s += static_cast<char>(0xF0 | (code >> 18));
      s += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  bool Escape(std::string& s)
  {
    if (this->Pos >= this->Size)
      return this->Fail("unterminated string");
    const char c = this->Text[this->Pos++];
    switch (c)
    {
      case '"': s += '"'; return true;
      case '\\': s += '\\'; return true;
      case '/': s += '/'; return true;
      case 'b': s += '\b'; return true;
      case 'f': s += '\f'; return true;
      case 'n': s += '\n'; return true;
      case 'r': s += '\r'; return true;
      case 't': s += '\t'; return true;
      case 'u': break;
      default: return this->Fail(std::string("unknown escape \\") + c + " in a string");
    }
    unsigned code = 0;
    if (!this->Hex4(code))
      return false;
    if (code >= 0xDC00 && code <= 0xDFFF)
      return this->Fail("a lone low surrogate \\u escape");
    if (code >= 0xD800 && code <= 0xDBFF)
    {
      unsigned low = 0;
      if (this->Size - this->Pos < 2 || this->Text[this->Pos] != '\\' ||
        this->Text[this->Pos + 1] != 'u')
        return this->Fail("a high surrogate \\u escape without its low half");
      this->Pos += 2;
      if (!this->Hex4(low))
        return false;
      if (low < 0xDC00 || low > 0xDFFF)
        return this->Fail("a high surrogate \\u escape without its low half");
      code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
    }
    AppendUtf8(s, code);
    return true;
  }

  bool ParseString(std::string& s)
  {
    ++this->Pos; // '"'
    for (;;)
    {
      if (this->Pos >= this->Size)
        return this->Fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(this->Text[this->Pos]);
      if (c == '"')
      {
        ++this->Pos;
        return true;
      }
      if (c < 0x20)
        return this->Fail("a control character inside a string");
      ++this->Pos;
      if (c == '\\')
      {
        if (!this->Escape(s))
          return false;
      }
      else
        s += static_cast<char>(c);
    }
  }

  // The JSON number grammar, checked by hand (strtod alone accepts "0x1", "inf", "1." ...).
  bool ParseNumber(Value& out)
  {
    const std::size_t start = this->Pos;
    auto digit = [&](std::size_t i) {
      return i < this->Size && this->Text[i] >= '0' && this->Text[i] <= '9';
    };
    std::size_t i = this->Pos;
    if (i < this->Size && this->Text[i] == '-')
      ++i;
    if (!digit(i))
      return this->Fail("expected a JSON value (object, array, string, number, true, false or null)");
    if (this->Text[i] == '0')
      ++i;
    else
      while (digit(i))
        ++i;
    bool integral = true;
    if (i < this->Size && this->Text[i] == '.')
    {
      integral = false;
      ++i;
      if (!digit(i))
        return this->Fail("a number needs digits after its '.'");
      while (digit(i))
        ++i;
    }
    if (i < this->Size && (this->Text[i] == 'e' || this->Text[i] == 'E'))
    {
      integral = false;
      ++i;
      if (i < this->Size && (this->Text[i] == '+' || this->Text[i] == '-'))
        ++i;
      if (!digit(i))
        return this->Fail("a number needs digits in its exponent");
      while (digit(i))
        ++i;
    }
    if (i - start > 400)
      return this->Fail("a number of more than 400 characters");
    // from_chars: correctly rounded (integers up to 2^53 exact) and independent of the locale.
    double value = 0.0;
    const auto parsed = std::from_chars(this->Text + start, this->Text + i, value);
    if (parsed.ec == std::errc::result_out_of_range || !std::isfinite(value))
      return this->Fail("the number " + std::string(this->Text + start, i - start) +
        " is out of the range of a double");
    if (parsed.ec != std::errc() || parsed.ptr != this->Text + i)
      return this->Fail("a malformed number");
    out.kind = Value::Kind::Number;
    out.number = value;
    // 2^53 itself is exact, but a longer literal may have been rounded to it: count digits.
    const std::size_t digits = i - start - (this->Text[start] == '-' ? 1 : 0);
    out.integral = integral &&
      (std::fabs(value) < 9007199254740992.0 || (std::fabs(value) == 9007199254740992.0 &&
        digits == 16 && std::memcmp(this->Text + i - 16, "9007199254740992", 16) == 0));
    this->Pos = i;
    return true;
  }

  const char* Text;
  std::size_t Size;
  int MaxDepth;
  std::size_t Pos = 0;
  std::string Error;
};

void WriteString(std::string& out, const std::string& s)
{
  out += '"';
  for (const char ch : s)
  {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\')
    {
      out += '\\';
      out += ch;
    }
    else if (c < 0x20)
    {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      out += escaped;
    }
    else
      out += ch;
  }
  out += '"';
}

void WriteValue(std::string& out, const Value& v)
{
  switch (v.kind)
  {
    case Value::Kind::Null:
      out += "null";
      return;
    case Value::Kind::Bool:
      out += v.boolean ? "true" : "false";
      return;
    case Value::Kind::Number:
    {
      char text[40];
      if (!std::isfinite(v.number))
        std::snprintf(text, sizeof(text), "null");
      else if (v.IsInteger())
        std::snprintf(text, sizeof(text), "%.0f", v.number);
      else
        std::snprintf(text, sizeof(text), "%.17g", v.number);
      out += text;
      return;
    }
    case Value::Kind::String:
      WriteString(out, v.text);
      return;
    case Value::Kind::Array:
      out += '[';
      for (std::size_t i = 0; i < v.items.size(); ++i)
      {
        if (i)
          out += ", ";
        WriteValue(out, v.items[i]);
      }
      out += ']';
      return;
    case Value::Kind::Object:
      out += '{';
      for (std::size_t i = 0; i < v.members.size(); ++i)
      {
        if (i)
          out += ", ";
        WriteString(out, v.members[i].first);
        out += ": ";
        WriteValue(out, v.members[i].second);
      }
      out += '}';
      return;
  }
}
} // namespace

bool Value::IsInteger() const
{
  return this->kind == Kind::Number && this->integral;
}

const Value* Value::Find(const std::string& key) const
{
  if (this->kind != Kind::Object)
    return nullptr;
  for (const auto& member : this->members)
    if (member.first == key)
      return &member.second;
  return nullptr;
}

bool Parse(const char* text, std::size_t size, Value& out, std::string& error,
  const ParseLimits& limits)
{
  out = Value();
  if (size > limits.maxBytes)
  {
    error = "JSON text of " + std::to_string(size) + " bytes, more than the " +
      std::to_string(limits.maxBytes) + " allowed";
    return false;
  }
  Parser parser(text, size, limits.maxDepth);
  return parser.Document(out, error);
}

std::string Write(const Value& value)
{
  std::string out;
  WriteValue(out, value);
  return out;
}

Value Number(double value)
{
  Value v;
  v.kind = Value::Kind::Number;
  v.number = value;
  v.integral = std::fabs(value) <= 9007199254740992.0 && std::floor(value) == value;
  return v;
}

Value String(const std::string& text)
{
  Value v;
  v.kind = Value::Kind::String;
  v.text = text;
  return v;
}

Value Array(std::vector<Value> items)
{
  Value v;
  v.kind = Value::Kind::Array;
  v.items = std::move(items);
  return v;
}
} // namespace json
} // namespace dti
