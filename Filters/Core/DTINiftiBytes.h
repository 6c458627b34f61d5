// DTINiftiBytes.h: the byte-level helpers that DTINifti.cxx (the header) and DTINiftiImage.cxx
// (the values) share; private to the core's NIfTI code.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>

namespace dti
{
namespace nifti
{
namespace bytes
{
constexpr std::size_t kHeaderBytes = 348;

template<class T>
inline T Load(const unsigned char* p, bool swap)
{
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    std::reverse(b, b + sizeof(T));
  T value;
  std::memcpy(&value, b, sizeof(T));
  return value;
}

inline std::string Text(const unsigned char* p, std::size_t n)
{
  std::size_t length = 0;
  while (length < n && p[length] != 0)
    ++length;
  return std::string(reinterpret_cast<const char*>(p), length);
}

inline std::string Number(double v)
{
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

} // namespace bytes
} // namespace nifti
} // namespace dti
