// DTINrrdValues.cxx: what the per-voxel values of a NRRD file mean (see DTINrrdGeometry.h):
// tensors converted to 9 rotated values (RotateTensor, ConvertTensor) and the DWI table
// (ParseDwi: modality:=DWMRI, DWMRI_b-value, DWMRI_gradient_NNNN, DWMRI_NEX_NNNN). Split from
// DTINrrdGeometry.cxx, which interprets the header's axes and geometry.
#include "DTINrrdGeometry.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace dti
{
namespace nrrd
{
namespace
{
bool Finite(double v)
{
  return std::isfinite(v);
}
} // namespace

Tensor RotateTensor(const Eigen::Matrix3d& rotation, const Tensor& d)
{
  return rotation * d * rotation.transpose();
}

void ConvertTensor(const double* values, Content content, const Eigen::Matrix3d& rotation,
  double out9[9], double& confidence)
{
  const bool masked = IsMasked(content);
  confidence = masked ? values[0] : 1.0;
  const double* v = values + (masked ? 1 : 0);
  Tensor d;
  const bool symmetric =
    content == Content::SymmetricTensor || content == Content::MaskedSymmetricTensor;
  if (symmetric)
  {
    d = ReadTensor(v, ComponentOrder::Nrrd6);
  }
  else
  {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        d(r, c) = v[3 * r + c];
  }
  Tensor out = RotateTensor(rotation, d);
  if (symmetric)
  {
    out = 0.5 * (out + out.transpose()).eval(); // round-off must not break the symmetry
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out9[3 * r + c] = out(r, c);
}

DwiStatus ParseDwi(const std::vector<std::pair<std::string, std::string>>& keyValues,
  std::size_t volumes, DwiTable& table, std::string& error)
{
  table = DwiTable();
  bool isDwi = false;
  bool haveB = false;
  std::map<std::size_t, Eigen::Vector3d> gradients;
  std::map<std::size_t, std::size_t> repeats;
  auto parseIndex = [](const std::string& digits, std::size_t& index) {
    if (digits.empty() || digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    index = static_cast<std::size_t>(std::stoul(digits));
    return true;
  };
  for (const auto& kv : keyValues)
  {
    const std::string& key = kv.first;
    const std::string& value = kv.second;
    if (key == "modality")
    {
      isDwi = value.find("DWMRI") != std::string::npos;
    }
    else if (key == "DWMRI_b-value")
    {
      std::istringstream s(value);
      if (!(s >> table.bValue) || !Finite(table.bValue) || table.bValue < 0)
      {
        error = "DWMRI_b-value '" + value + "' is not a non-negative number";
        return DwiStatus::Error;
      }
      haveB = true;
    }
    else if (key.rfind("DWMRI_gradient_", 0) == 0)
    {
      std::size_t index;
      if (!parseIndex(key.substr(15), index))
      {
        error = "cannot read the index of key '" + key + "'";
        return DwiStatus::Error;
      }
      std::istringstream s(value);
      Eigen::Vector3d g;
      if (!(s >> g[0] >> g[1] >> g[2]) || !g.allFinite())
      {
        error = key + " '" + value + "' is not three finite numbers";
        return DwiStatus::Error;
      }
      gradients[index] = g;
    }
    else if (key.rfind("DWMRI_NEX_", 0) == 0)
    {
      std::size_t index, count = 0;
      if (!parseIndex(key.substr(10), index) || !parseIndex(value, count) || count == 0)
      {
        error = key + " '" + value + "' is not a positive repeat count";
        return DwiStatus::Error;
      }
      repeats[index] = count;
    }
  }
  if (!isDwi)
  {
    return DwiStatus::NotDwi;
  }
  if (!haveB)
  {
    error = "the DWI header has no DWMRI_b-value";
    return DwiStatus::Error;
  }
  // DWMRI_NEX_i = n: gradient i stands for itself and the n - 1 volumes after it.
  for (const auto& r : repeats)
  {
    auto source = gradients.find(r.first);
    if (source == gradients.end())
    {
      error = "DWMRI_NEX_" + std::to_string(r.first) + " repeats a gradient that is not given";
      return DwiStatus::Error;
    }
    for (std::size_t k = 1; k < r.second && r.first + k < volumes; ++k)
    {
      if (gradients.count(r.first + k) == 0)
        gradients[r.first + k] = source->second;
    }
  }
  for (std::size_t i = 0; i < volumes; ++i)
  {
    auto g = gradients.find(i);
    if (g == gradients.end())
    {
      error = "the DWI header has no gradient for volume " + std::to_string(i) + " of " +
        std::to_string(volumes);
      return DwiStatus::Error;
    }
    table.gradients.push_back(g->second);
  }
  if (gradients.size() != volumes)
  {
    error = "the DWI header has " + std::to_string(gradients.size()) +
      " gradients for " + std::to_string(volumes) + " volumes";
    return DwiStatus::Error;
  }
  // NA-MIC convention: DWMRI_b-value belongs to the longest gradient, shorter ones scale it
  // by their squared relative length. Directions are returned with unit length (0 for b = 0).
  double longest = 0;
  for (const Eigen::Vector3d& g : table.gradients)
    longest = std::max(longest, g.norm());
  for (Eigen::Vector3d& g : table.gradients)
  {
    const double length = g.norm();
    table.bValues.push_back(longest > 0 ? table.bValue * (length / longest) * (length / longest) : 0.0);
    g = length > 0 ? Eigen::Vector3d(g / length) : Eigen::Vector3d::Zero();
  }
  return DwiStatus::Ok;
}
} // namespace nrrd
} // namespace dti
