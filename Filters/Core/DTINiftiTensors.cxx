#include "DTINiftiTensors.h"

#include <Eigen/Geometry>

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cstdio>

namespace dti
{
namespace nifti
{
namespace
{
// The one table of layouts (see the header). Order: the enum's.
const std::array<LayoutInfo, 7> kLayouts = { {
  { Layout::Auto, "Auto", "", ComponentOrder::Vtk9, 0, Frame::World },
  { Layout::LowerTriangle, "Lower Triangle (NIfTI, DIPY)", "NIfTI intent 1005 / DIPY",
    ComponentOrder::Dipy6, 6, Frame::FslVoxel },
  { Layout::UpperTriangle, "Upper Triangle (FSL)", "FSL dtifit --save_tensor",
    ComponentOrder::Nrrd6, 6, Frame::FslVoxel },
  { Layout::Mrtrix, "Diagonal First (MRtrix3)", "MRtrix3 dwi2tensor", ComponentOrder::Mrtrix6, 6,
    Frame::World },
  { Layout::Full, "Full 3x3", "NIfTI intent 1004 (row-major 3x3)", ComponentOrder::Vtk9, 9,
    Frame::World },
  { Layout::EigenSet, "DTIFit Eigen Set (_V1 _L1 ...)", "FSL dtifit _V1/_V2/_V3/_L1/_L2/_L3",
    ComponentOrder::Vtk9, 3, Frame::FslVoxel },
  { Layout::NotTensor, "Not A Tensor", "", ComponentOrder::Vtk9, 0, Frame::World },
} };

bool EndsWith(const std::string& s, const std::string& tail)
{
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool IsFile(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && !S_ISDIR(st.st_mode);
}

// The prefix before _V1.nii[.gz] ("" when the name does not end so).
std::string EigenSetPrefix(const std::string& path)
{
  for (const char* tail : { "_V1.nii.gz", "_V1.nii" })
    if (EndsWith(path, tail))
      return path.substr(0, path.size() - std::string(tail).size());
  return std::string();
}

// Which Auto layout a header suggests, and why (without the frame).
Layout AutoLayout(const Header& h, const std::string& path, std::uint64_t perVoxel, bool& assumed,
  std::string& reason)
{
  assumed = false;
  const bool fiveD = h.dim[0] == 5 && h.dim[4] == 1;
  if (perVoxel == 3 && IsEigenSetName(path))
  {
    reason = "the name ends in _V1: FSL dtifit's eigenvector file, read with its _V2/_V3 and "
             "_L1/_L2/_L3 siblings as tensors (set TensorLayout to Not A Tensor to read V1 "
             "alone as vectors)";
    return Layout::EigenSet;
  }
  if (perVoxel == 6 && (h.intentCode == kIntentSymMatrix || fiveD))
  {
    reason = h.intentCode == kIntentSymMatrix
      ? "intent code 1005 (NIFTI_INTENT_SYMMATRIX): lower triangle xx xy yy xz yz zz"
      : "5-D with dim[5] = 6 (NIfTI's symmetric-matrix shape, as DIPY writes): lower triangle "
        "xx xy yy xz yz zz";
    return Layout::LowerTriangle;
  }
  if (perVoxel == 9 && (h.intentCode == kIntentGenMatrix || (fiveD && h.dim[5] == 9)))
  {
    reason = "intent code 1004 or 5-D with dim[5] = 9: a full row-major 3x3 matrix";
    return Layout::Full;
  }
  if (perVoxel == 6 && h.dim[0] == 4)
  {
    assumed = true;
    if (h.description.compare(0, 6, "MRtrix") == 0)
    {
      reason = "6 volumes without an intent code and the description '" + h.description +
        "': assumed MRtrix3's order xx yy zz xy xz yz (dwi2tensor; mrconvert writes that "
        "description)";
      return Layout::Mrtrix;
    }
    reason = "6 volumes without an intent code: assumed FSL dtifit's upper triangle xx xy xz "
             "yy yz zz (the 4-D tensor file without an intent that is most common; DIPY "
             "writes 5-D intent-1005 files, MRtrix3's say 'MRtrix' in their description)";
    return Layout::UpperTriangle;
  }
  if (h.intentCode == kIntentSymMatrix || h.intentCode == kIntentGenMatrix)
  {
    // A matrix intent on a file that cannot hold one voxel's matrix: said, not silently dropped.
    assumed = true;
    reason = "intent code " + std::to_string(h.intentCode) + " (a matrix) but " +
      std::to_string(perVoxel) + " value(s) a voxel, expected " +
      (h.intentCode == kIntentSymMatrix ? "6" : "9") + ": read as image scalars";
    return Layout::NotTensor;
  }
  reason =
    std::to_string(perVoxel) + " value(s) a voxel and no tensor intent: read as image scalars";
  return Layout::NotTensor;
}
} // namespace

const LayoutInfo& InfoOf(Layout layout)
{
  const int i = static_cast<int>(layout);
  return kLayouts[i >= 0 && i < static_cast<int>(kLayouts.size()) ? i : 6];
}

const char* FrameName(Frame frame)
{
  switch (frame)
  {
    case Frame::World:
      return "World";
    case Frame::FslVoxel:
      return "FSL Voxel";
    default:
      return "Auto";
  }
}

bool IsEigenSetName(const std::string& path)
{
  return !EigenSetPrefix(path).empty();
}

bool ChooseLayout(const Header& h, const std::string& path, Layout layout, Frame frame,
  LayoutChoice& choice, std::string& error)
{
  choice = LayoutChoice();
  std::uint64_t voxels = 0, perVoxel = 0;
  if (!CountValues(h, voxels, perVoxel, error))
    return false;
  if (layout == Layout::Auto)
  {
    choice.layout = AutoLayout(h, path, perVoxel, choice.assumed, choice.reason);
  }
  else
  {
    const LayoutInfo& info = InfoOf(layout);
    if (layout != Layout::NotTensor && perVoxel != static_cast<std::uint64_t>(info.values))
    {
      error = std::string("TensorLayout is ") + info.name + ", which needs " +
        std::to_string(info.values) + " values a voxel (dim[4..7]), but the file has " +
        std::to_string(perVoxel);
      return false;
    }
    if (layout == Layout::EigenSet && !IsEigenSetName(path))
    {
      error = "TensorLayout is the dtifit eigen set, which reads a file named *_V1.nii or "
              "*_V1.nii.gz with its _V2/_V3/_L1/_L2/_L3 siblings";
      return false;
    }
    choice.layout = layout;
    choice.reason = std::string("TensorLayout set to ") + info.name;
  }
  if (choice.layout == Layout::NotTensor)
  {
    return true;
  }
  const LayoutInfo& info = InfoOf(choice.layout);
  choice.frame = frame == Frame::Auto ? info.frame : frame;
  choice.reason += std::string("; frame ") + FrameName(choice.frame) +
    (frame == Frame::Auto ? std::string(" (") + info.tool + "'s)" : std::string(" (set)")) +
    ". Change TensorLayout and TensorFrame if the file came from another tool.";
  return true;
}

bool CheckGuessAgainstValues(const Image& image, Frame frame, LayoutChoice& choice)
{
  if (!choice.assumed || image.ValuesPerVoxel() != 6)
    return false;
  const Layout orders[3] = { Layout::UpperTriangle, Layout::Mrtrix, Layout::LowerTriangle };
  const int diagonal[3][3] = { { 0, 3, 5 }, { 0, 1, 2 }, { 0, 2, 5 } };
  const std::uint64_t voxels = image.Voxels();
  const std::uint64_t step = std::max<std::uint64_t>(1, voxels >> 20);
  std::uint64_t counted = 0, positive[3] = { 0, 0, 0 };
  for (std::uint64_t v = 0; v < voxels; v += step)
  {
    double values[6];
    bool zero = true;
    for (int c = 0; c < 6; ++c)
    {
      values[c] = image.Value(v, static_cast<std::uint64_t>(c));
      zero = zero && values[c] == 0;
    }
    if (zero)
      continue;
    ++counted;
    for (int o = 0; o < 3; ++o)
      positive[o] +=
        values[diagonal[o][0]] > 0 && values[diagonal[o][1]] > 0 && values[diagonal[o][2]] > 0;
  }
  if (counted == 0)
    return false;
  double share[3];
  int guessed = 0, best = 0;
  for (int o = 0; o < 3; ++o)
  {
    share[o] = static_cast<double>(positive[o]) / static_cast<double>(counted);
    guessed = orders[o] == choice.layout ? o : guessed;
    best = share[o] > share[best] ? o : best;
  }
  char text[200];
  std::snprintf(text, sizeof text,
    " Voxels whose diagonal entries are all > 0 in each order: upper triangle %.1f%%, "
    "diagonal first %.1f%%, lower triangle %.1f%% (of %llu non-zero voxels).",
    100 * share[0], 100 * share[1], 100 * share[2], static_cast<unsigned long long>(counted));
  if (share[guessed] < 0.9 && share[best] >= 0.97 && best != guessed)
  {
    const LayoutInfo& info = InfoOf(orders[best]);
    choice.layout = orders[best];
    choice.frame = frame == Frame::Auto ? info.frame : frame;
    choice.reason = std::string("6 volumes without an intent code: the values say ") + info.name +
      " (" + info.tool + "), not the " + InfoOf(orders[guessed]).name + " that the header " +
      "suggested;" + text + " Frame " + FrameName(choice.frame) +
      ". Change TensorLayout and TensorFrame if the file came from another tool.";
    return true;
  }
  choice.reason += text;
  return false;
}

Eigen::Matrix3d FrameToWorld(Frame frame, const Eigen::Matrix3d& a)
{
  if (frame != Frame::FslVoxel)
    return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d q = PolarRotation(a);
  if (a.determinant() > 0)
    q.col(0) = -q.col(0); // FSL's frame is left-handed: x negated for right-handed images
  return q;
}

Tensor FileTensor(const Image& image, Layout layout, std::uint64_t voxel)
{
  const LayoutInfo& info = InfoOf(layout);
  double values[9];
  for (int c = 0; c < info.values; ++c)
    values[c] = image.Value(voxel, static_cast<std::uint64_t>(c));
  return ReadTensor(values, info.order);
}

bool FindEigenSet(const std::string& v1Path, EigenSetPaths& paths, std::string& error)
{
  paths = EigenSetPaths();
  const std::string prefix = EigenSetPrefix(v1Path);
  if (prefix.empty())
  {
    error = "the name does not end in _V1.nii or _V1.nii.gz";
    return false;
  }
  auto find = [&](const char* tag)
  {
    for (const char* ext : { ".nii.gz", ".nii" })
    {
      const std::string candidate = prefix + "_" + tag + ext;
      if (IsFile(candidate))
        return candidate;
    }
    return std::string();
  };
  paths.v[0] = v1Path;
  paths.v[1] = find("V2");
  paths.v[2] = find("V3");
  const char* names[3] = { "L1", "L2", "L3" };
  std::string missing;
  for (int i = 0; i < 3; ++i)
  {
    paths.l[i] = find(names[i]);
    if (paths.l[i].empty())
      missing += std::string(missing.empty() ? "" : ", ") + prefix + "_" + names[i] + ".nii[.gz]";
  }
  if (paths.v[1].empty() && paths.v[2].empty())
    missing = prefix + "_V2.nii[.gz] (or _V3)" + (missing.empty() ? "" : ", ") + missing;
  if (!missing.empty())
  {
    error = "a dtifit eigen set needs _V1, _V2 (or _V3), _L1, _L2 and _L3 files side by side; "
            "missing: " +
      missing + " (or set TensorLayout to Not A Tensor to read the vectors alone)";
    return false;
  }
  return true;
}

Tensor EigenSetTensor(const Image* v[3], const Image* l[3], std::uint64_t voxel)
{
  Vector3 e[3];
  for (int i = 0; i < 3; ++i)
  {
    e[i].setZero();
    if (v[i])
    {
      for (int c = 0; c < 3; ++c)
        e[i][c] = v[i]->Value(voxel, static_cast<std::uint64_t>(c));
      const double n = e[i].norm();
      e[i] = n > 0 ? Vector3(e[i] / n) : Vector3::Zero();
    }
  }
  if (!v[2])
    e[2] = e[0].cross(e[1]);
  if (!v[1])
    e[1] = e[2].cross(e[0]);
  Tensor d = Tensor::Zero();
  for (int i = 0; i < 3; ++i)
    d += l[i]->Value(voxel, 0) * (e[i] * e[i].transpose());
  return 0.5 * (d + d.transpose());
}
} // namespace nifti
} // namespace dti
