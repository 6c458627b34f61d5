// FuzzNifti.cxx: libFuzzer harness of the core's NIfTI-1 code (DTINifti.h, DTINiftiImage.cxx,
// DTINiftiTensors.h): header parsing in both byte orders, the voxel-to-world matrix, .nii
// mapping and .nii.gz inflation with their size checks, the Auto layout rules and their check
// against the values, the tensors of every layout rotated into world.
//
// An input is one options byte and a file: bit 0 of the byte gzips the file (.nii.gz), the
// rest picks TensorLayout (mod 7) and TensorFrame (mod 3) as the reader would get them. Besides
// the sanitizers, the harness aborts on what the code must never do: succeed with an error set,
// fail without one, accept a .nii whose values run past the file's end, give a non-finite
// matrix or a singular one, a Layout that does not fit the values a voxel has, or a tensor
// that is not symmetric.
#include "DTINifti.h"
#include "DTINiftiTensors.h"

#include <Eigen/Dense>
#include <zlib.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{
namespace nii = dti::nifti;

void Require(bool condition, const char* what)
{
  if (!condition)
  {
    std::fprintf(stderr, "FuzzNifti: %s\n", what);
    std::abort();
  }
}

// The input's file on disk (the readers take paths), plain or gzipped.
std::string WriteInput(const uint8_t* data, size_t size, bool gz)
{
  static const std::string base = "/tmp/fuzz-nifti-" + std::to_string(::getpid());
  const std::string path = base + (gz ? ".nii.gz" : ".nii");
  if (gz)
  {
    gzFile f = gzopen(path.c_str(), "wb1");
    Require(f != nullptr, "cannot write the input");
    if (size > 0)
      gzwrite(f, data, static_cast<unsigned>(size));
    gzclose(f);
  }
  else
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    Require(f != nullptr, "cannot write the input");
    if (size > 0)
      std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

void CheckTensors(const nii::Image& image, const nii::LayoutChoice& choice,
  const Eigen::Matrix4d& matrix)
{
  const nii::LayoutInfo& info = nii::InfoOf(choice.layout);
  Require(image.ValuesPerVoxel() == static_cast<std::uint64_t>(info.values),
    "a layout that does not fit the values a voxel has");
  const Eigen::Matrix3d q = nii::FrameToWorld(choice.frame, matrix.topLeftCorner<3, 3>());
  Require(q.allFinite() && std::abs(std::abs(q.determinant()) - 1) < 1e-9,
    "the frame's rotation is not orthogonal");
  const std::uint64_t n = std::min<std::uint64_t>(image.Voxels(), 4096);
  for (std::uint64_t v = 0; v < n; ++v)
  {
    const dti::Tensor d = nii::FileTensor(image, choice.layout, v);
    const dti::Tensor w = q * d * q.transpose();
    if (d.allFinite() && w.allFinite())
      Require((w - w.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1 + w.cwiseAbs().maxCoeff()),
        "a world tensor that is not symmetric");
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if (size < 1)
    return 0;
  const bool gz = data[0] & 1;
  const auto layout = static_cast<nii::Layout>((data[0] >> 1) % 7);
  const auto frame = static_cast<nii::Frame>((data[0] >> 4) % 3);
  const std::string path = WriteInput(data + 1, size - 1, gz);
  nii::Image image;
  std::string error;
  const bool read = image.ReadValues(path, 64.0 * 1024 * 1024, error);
  Require(read == error.empty(), "ReadValues: success with an error, or failure without one");
  if (!read)
    return 0;
  Require(image.IsCompressed() == gz, "gzip not recognised");
  if (!gz)
    Require(image.GetHeader().voxOffset + static_cast<double>(image.ValueBytes()) <=
        static_cast<double>(size - 1),
      "a .nii accepted whose values run past the end of the file");
  // The first and the very last value are there (ASan or the mapping's end would say).
  volatile double first = image.Raw(0, 0);
  volatile double last = image.Raw(image.Voxels() - 1, image.ValuesPerVoxel() - 1);
  (void)first;
  (void)last;
  Eigen::Matrix4d matrix;
  nii::MatrixSource source;
  std::string warning;
  const bool placed = nii::VoxelToWorld(image.GetHeader(), matrix, source, warning, error);
  Require(placed == error.empty(), "VoxelToWorld: success with an error, or the reverse");
  if (!placed)
    return 0;
  Require(matrix.allFinite() && std::abs(matrix.topLeftCorner<3, 3>().determinant()) > 0,
    "a non-finite or singular matrix accepted");
  nii::LayoutChoice choice;
  error.clear();
  const bool chosen = nii::ChooseLayout(image.GetHeader(), path, layout, frame, choice, error);
  Require(chosen == error.empty(), "ChooseLayout: success with an error, or the reverse");
  if (!chosen || choice.layout == nii::Layout::NotTensor || choice.layout == nii::Layout::EigenSet)
    return 0;
  Require(!choice.reason.empty(), "a layout chosen without a reason");
  nii::CheckGuessAgainstValues(image, frame, choice);
  CheckTensors(image, choice, matrix);
  return 0;
}
