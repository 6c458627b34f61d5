// DTIColumn.h: a growable block of values that a VTK array can adopt without a copy.
//
// The plugin's large outputs (tracked fibers, loaded tractograms) are written once, into the
// memory that becomes the output array: a DTIMemory.h block (huge pages, grown by mremap with
// no copy). Column is that block with a count; Release() hands it on (free it with
// dti::FreeMemory, which is what dtivtk::AdoptMemory installs as the VTK array's free function).
#pragma once

#include "DTIMemory.h"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace dti
{
template <class T>
class Column
{
public:
  Column() = default;
  Column(const Column&) = delete;
  Column& operator=(const Column&) = delete;
  Column(Column&& other) noexcept { this->Swap(other); }
  Column& operator=(Column&& other) noexcept
  {
    Column moved(std::move(other));
    this->Swap(moved);
    return *this;
  }
  ~Column() { FreeMemory(this->Values); }

  /// Grows the capacity to at least n values (x1.5 steps); false when memory is exhausted
  /// (the column is unchanged then).
  bool Reserve(std::size_t n)
  {
    if (n <= this->Capacity)
      return true;
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T))
      return false;
    std::size_t grown = std::max<std::size_t>(n, 1024);
    if (this->Capacity + this->Capacity / 2 > grown &&
      this->Capacity + this->Capacity / 2 <= std::numeric_limits<std::size_t>::max() / sizeof(T))
      grown = this->Capacity + this->Capacity / 2;
    void* values = GrowMemory(this->Values, grown * sizeof(T));
    if (!values)
      return false;
    this->Values = static_cast<T*>(values);
    this->Capacity = grown;
    return true;
  }
  /// Exactly n values of capacity at least (no x1.5 step): for sizes known up front.
  bool ReserveExactly(std::size_t n)
  {
    if (n <= this->Capacity)
      return true;
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T))
      return false;
    void* values = GrowMemory(this->Values, n * sizeof(T));
    if (!values)
      return false;
    this->Values = static_cast<T*>(values);
    this->Capacity = n;
    return true;
  }
  /// Appends one value; false when memory is exhausted.
  bool Push(const T& value)
  {
    if (this->Count == this->Capacity && !this->Reserve(this->Count + 1))
      return false;
    this->Values[this->Count++] = value;
    return true;
  }
  void Resize(std::size_t n) { this->Count = n; } ///< within the capacity
  T* Data() { return this->Values; }
  const T* Data() const { return this->Values; }
  T& operator[](std::size_t i) { return this->Values[i]; }
  const T& operator[](std::size_t i) const { return this->Values[i]; }
  std::size_t Size() const { return this->Count; }
  bool Empty() const { return this->Count == 0; }
  void Clear()
  {
    FreeMemory(this->Values);
    this->Values = nullptr;
    this->Count = this->Capacity = 0;
  }

  /// Gives the values away (shrunk to size; null when empty); the column is empty afterwards.
  /// Free them with dti::FreeMemory.
  T* Release()
  {
    T* values = this->Values;
    if (values && this->Count < this->Capacity && this->Count > 0)
    {
      // Shrinking in place never fails; keep the larger block if it does.
      if (void* shrunk = GrowMemory(values, this->Count * sizeof(T)))
        values = static_cast<T*>(shrunk);
    }
    if (this->Count == 0)
    {
      FreeMemory(values);
      values = nullptr;
    }
    this->Values = nullptr;
    this->Count = this->Capacity = 0;
    return values;
  }

private:
  void Swap(Column& other) noexcept
  {
    std::swap(this->Values, other.Values);
    std::swap(this->Count, other.Count);
    std::swap(this->Capacity, other.Capacity);
  }
  T* Values = nullptr;
  std::size_t Count = 0, Capacity = 0;
};
} // namespace dti
