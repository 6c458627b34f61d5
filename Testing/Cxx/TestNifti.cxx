// The NIfTI-1 core (DTINifti.h, DTINiftiTensors.h): headers built byte by byte here in both
// byte orders, the qform's quaternion against matrices worked out by hand, sform > qform >
// pixdim, the Auto layout rules, FSL's x flip, dtifit eigen sets, and bad headers and files.
#include "DTINifti.h"
#include "DTINiftiTensors.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace
{
namespace nii = dti::nifti;

// A NIfTI-1 header of 352 bytes (348 + the extension flag) in the given byte order.
struct HeaderBytes
{
  std::vector<unsigned char> bytes = std::vector<unsigned char>(352, 0);
  bool swap = false;

  template<class T>
  void Put(std::size_t at, T value)
  {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (this->swap)
      std::reverse(b, b + sizeof(T));
    std::memcpy(this->bytes.data() + at, b, sizeof(T));
  }
  void Dim(std::vector<int> d)
  {
    this->Put<std::int16_t>(40, static_cast<std::int16_t>(d.size()));
    for (std::size_t i = 0; i < d.size(); ++i)
      this->Put<std::int16_t>(42 + 2 * i, static_cast<std::int16_t>(d[i]));
  }
  void PixDim(int i, float v) { this->Put<float>(76 + 4 * i, v); }
  void Sform(const float rows[3][4])
  {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        this->Put<float>(280 + 16 * r + 4 * c, rows[r][c]);
  }
  void Text(std::size_t at, const char* text)
  {
    std::memcpy(this->bytes.data() + at, text, std::strlen(text));
  }
};

HeaderBytes Basic(bool swap, std::vector<int> dim = { 2, 3, 4 }, std::int16_t datatype = 16)
{
  HeaderBytes h;
  h.swap = swap;
  h.Put<std::int32_t>(0, 348);
  h.Dim(dim);
  h.Put<std::int16_t>(70, datatype);
  h.Put<std::int16_t>(72, static_cast<std::int16_t>(8 * std::max(1, nii::BytesPerValue(datatype))));
  for (int i = 1; i <= 3; ++i)
    h.PixDim(i, 1.0f + i); // 2, 3, 4 mm
  h.PixDim(0, 1.0f);
  h.Put<float>(108, 352.0f);
  h.Text(344, "n+1");
  return h;
}

bool Parse(const HeaderBytes& h, nii::Header& out, std::string& error)
{
  return nii::ParseHeader(h.bytes.data(), h.bytes.size(), out, error);
}

std::string TempPath(const std::string& name)
{
  return ::testing::TempDir() + "dtinifti_" + name;
}

void WriteFile(const std::string& path, const std::vector<unsigned char>& bytes)
{
  std::ofstream(path, std::ios::binary)
    .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A file with header `h` and float32 values `values` (in the header's byte order).
std::vector<unsigned char> FileBytes(HeaderBytes h, const std::vector<float>& values)
{
  for (float v : values)
  {
    h.bytes.resize(h.bytes.size() + 4);
    h.Put<float>(h.bytes.size() - 4, v);
  }
  return h.bytes;
}
} // namespace

TEST(Nifti, HeaderInBothByteOrders)
{
  for (bool swap : { false, true })
  {
    HeaderBytes h = Basic(swap, { 2, 3, 4, 6 });
    h.Put<std::int16_t>(68, nii::kIntentSymMatrix);
    h.Put<float>(112, 2.0f);
    h.Put<float>(116, -1.0f);
    h.Put<std::int16_t>(252, 1);
    h.Put<float>(268, 10.0f);
    h.Text(148, "FSL5.0");
    nii::Header out;
    std::string error;
    ASSERT_TRUE(Parse(h, out, error)) << error;
    EXPECT_EQ(out.swapped, swap);
    EXPECT_EQ(out.dim[0], 4);
    EXPECT_EQ(out.dim[4], 6);
    EXPECT_EQ(out.dim[5], 1); // unused dimensions are 1
    EXPECT_EQ(out.datatype, nii::Float32);
    EXPECT_EQ(out.intentCode, nii::kIntentSymMatrix);
    EXPECT_EQ(out.sclSlope, 2.0);
    EXPECT_EQ(out.sclInter, -1.0);
    EXPECT_EQ(out.pixdim[3], 4.0);
    EXPECT_EQ(out.qformCode, 1);
    EXPECT_EQ(out.qoffset[0], 10.0);
    EXPECT_EQ(out.description, "FSL5.0");
    std::uint64_t voxels = 0, perVoxel = 0;
    ASSERT_TRUE(nii::CountValues(out, voxels, perVoxel, error));
    EXPECT_EQ(voxels, 24u);
    EXPECT_EQ(perVoxel, 6u);
  }
}

TEST(Nifti, QFormQuaternionByHand)
{
  // 90 degrees about z: a = cos 45, d = sin 45; R = [0 -1 0; 1 0 0; 0 0 1]; pixdim 2 3 4,
  // qfac -1 negates the third column: columns (0 2 0), (-3 0 0), (0 0 -4).
  HeaderBytes h = Basic(false);
  h.Put<std::int16_t>(252, 1);
  h.Put<float>(264, static_cast<float>(std::sqrt(0.5)));
  h.Put<float>(268, 1.0f);
  h.Put<float>(272, -2.0f);
  h.Put<float>(276, 3.0f);
  h.PixDim(0, -1.0f);
  nii::Header out;
  std::string error, warning;
  ASSERT_TRUE(Parse(h, out, error)) << error;
  Eigen::Matrix4d expected;
  expected << 0, -3, 0, 1, 2, 0, 0, -2, 0, 0, -4, 3, 0, 0, 0, 1;
  EXPECT_LT((nii::QFormMatrix(out) - expected).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::Matrix4d m;
  nii::MatrixSource source;
  ASSERT_TRUE(nii::VoxelToWorld(out, m, source, warning, error)) << error;
  EXPECT_EQ(source, nii::MatrixSource::QForm);
  EXPECT_TRUE(warning.empty());

  // 180 degrees about x: b = 1, a = 0 (1 - b^2 < 1e-7 takes nifti1_io's branch): diag(1 -1 -1).
  HeaderBytes flip = Basic(true);
  flip.Put<std::int16_t>(252, 2);
  flip.Put<float>(256, 1.0f);
  ASSERT_TRUE(Parse(flip, out, error)) << error;
  expected << 2, 0, 0, 0, 0, -3, 0, 0, 0, 0, -4, 0, 0, 0, 0, 1;
  EXPECT_LT((nii::QFormMatrix(out) - expected).cwiseAbs().maxCoeff(), 1e-6);

  // A general quaternion against Eigen's own rotation of the same (w, x, y, z).
  HeaderBytes general = Basic(false);
  general.Put<std::int16_t>(252, 1);
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.8, 0.2, -0.3, 0.4).normalized();
  general.Put<float>(256, static_cast<float>(q.x()));
  general.Put<float>(260, static_cast<float>(q.y()));
  general.Put<float>(264, static_cast<float>(q.z()));
  ASSERT_TRUE(Parse(general, out, error)) << error;
  const Eigen::Matrix3d r = q.toRotationMatrix() * Eigen::Vector3d(2, 3, 4).asDiagonal();
  EXPECT_LT((nii::QFormMatrix(out).topLeftCorner<3, 3>() - r).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Nifti, SformBeforeQformBeforePixdim)
{
  HeaderBytes h = Basic(false);
  const float rows[3][4] = { { 0, 0, 4, -5 }, { -2, 0, 0, 6 }, { 0, 3, 0, 7 } };
  h.Sform(rows);
  h.Put<std::int16_t>(252, 1); // qform: identity rotation, a different matrix
  h.Put<std::int16_t>(254, 1);
  nii::Header out;
  std::string error, warning;
  Eigen::Matrix4d m;
  nii::MatrixSource source;
  ASSERT_TRUE(Parse(h, out, error));
  ASSERT_TRUE(nii::VoxelToWorld(out, m, source, warning, error)) << error;
  EXPECT_EQ(source, nii::MatrixSource::SForm);
  EXPECT_EQ(m(1, 0), -2);
  EXPECT_EQ(m(0, 2), 4);
  EXPECT_EQ(m(2, 3), 7);
  h.Put<std::int16_t>(254, 0);
  ASSERT_TRUE(Parse(h, out, error));
  ASSERT_TRUE(nii::VoxelToWorld(out, m, source, warning, error));
  EXPECT_EQ(source, nii::MatrixSource::QForm);
  EXPECT_EQ(m(0, 0), 2);
  h.Put<std::int16_t>(252, 0);
  ASSERT_TRUE(Parse(h, out, error));
  ASSERT_TRUE(nii::VoxelToWorld(out, m, source, warning, error));
  EXPECT_EQ(source, nii::MatrixSource::PixDim);
  EXPECT_EQ(m(2, 2), 4);
  EXPECT_NE(warning.find("pixdim"), std::string::npos);
  h.Put<std::int16_t>(254, 1);
  h.bytes[123] = 1; // xyzt_units: metres
  ASSERT_TRUE(Parse(h, out, error));
  ASSERT_TRUE(nii::VoxelToWorld(out, m, source, warning, error));
  EXPECT_NE(warning.find("metres"), std::string::npos) << warning;
}

TEST(Nifti, SingularOrNaNMatrix)
{
  HeaderBytes h = Basic(false);
  h.Put<std::int16_t>(254, 1);
  const float singular[3][4] = { { 1, 2, 0, 0 }, { 2, 4, 0, 0 }, { 0, 0, 1, 0 } };
  h.Sform(singular);
  nii::Header out;
  std::string error, warning;
  Eigen::Matrix4d m;
  nii::MatrixSource source;
  ASSERT_TRUE(Parse(h, out, error));
  EXPECT_FALSE(nii::VoxelToWorld(out, m, source, warning, error));
  EXPECT_NE(error.find("singular"), std::string::npos) << error;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float withNaN[3][4] = { { 1, 0, 0, nan }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 } };
  h.Sform(withNaN);
  ASSERT_TRUE(Parse(h, out, error));
  EXPECT_FALSE(nii::VoxelToWorld(out, m, source, warning, error));
  EXPECT_NE(error.find("NaN"), std::string::npos) << error;
}

TEST(Nifti, BadHeaders)
{
  nii::Header out;
  std::string error;
  auto fails = [&](const HeaderBytes& h, const char* words)
  {
    error.clear();
    EXPECT_FALSE(Parse(h, out, error));
    EXPECT_NE(error.find(words), std::string::npos) << error;
  };
  EXPECT_FALSE(nii::ParseHeader(Basic(false).bytes.data(), 100, out, error));
  EXPECT_NE(error.find("fewer than the 348"), std::string::npos);
  HeaderBytes h = Basic(false);
  h.Put<std::int32_t>(0, 1234);
  fails(h, "expected 348");
  h.Put<std::int32_t>(0, 540);
  fails(h, "NIfTI-2");
  h = Basic(false);
  h.Text(344, "ni1");
  fails(h, ".hdr/.img");
  h = Basic(false, { 2, 3, 4, 1, 1, 1, 1, 1 });
  fails(h, "dim[0] is 8");
  h = Basic(false, { 2, -3, 4 });
  fails(h, "dim[2] is -3");
  h = Basic(false, { 2, 3, 4 }, 32);
  fails(h, "complex64");
  h = Basic(false);
  h.Put<std::int16_t>(72, 16);
  fails(h, "bitpix");
  h = Basic(false);
  h.Put<float>(108, 100.0f);
  fails(h, "vox_offset");
  h = Basic(false, { 32767, 32767, 32767, 32767, 32767, 32767, 32767 });
  ASSERT_TRUE(Parse(h, out, error)) << error;
  std::uint64_t voxels = 0, perVoxel = 0;
  EXPECT_FALSE(nii::CountValues(out, voxels, perVoxel, error));
  EXPECT_NE(error.find("2^59"), std::string::npos) << error;
}

TEST(Nifti, LayoutRules)
{
  nii::Header out;
  std::string error;
  nii::LayoutChoice choice;
  auto choose = [&](const HeaderBytes& h, const std::string& name, nii::Layout layout)
  {
    EXPECT_TRUE(Parse(h, out, error)) << error;
    return nii::ChooseLayout(out, name, layout, nii::Frame::Auto, choice, error);
  };
  HeaderBytes h = Basic(false, { 2, 3, 4, 1, 6 });
  ASSERT_TRUE(choose(h, "t.nii", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::LowerTriangle); // 5-D, dim[5] = 6
  EXPECT_EQ(choice.frame, nii::Frame::FslVoxel);
  EXPECT_FALSE(choice.assumed);
  h = Basic(false, { 2, 3, 4, 6 });
  h.Put<std::int16_t>(68, nii::kIntentSymMatrix);
  ASSERT_TRUE(choose(h, "t.nii", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::LowerTriangle);
  h = Basic(false, { 2, 3, 4, 6 });
  ASSERT_TRUE(choose(h, "t.nii", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::UpperTriangle);
  EXPECT_TRUE(choice.assumed);
  EXPECT_NE(choice.reason.find("Change TensorLayout"), std::string::npos);
  h.Text(148, "MRtrix version: 3.0.3");
  ASSERT_TRUE(choose(h, "t.nii", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::Mrtrix);
  EXPECT_EQ(choice.frame, nii::Frame::World);
  EXPECT_TRUE(choice.assumed);
  ASSERT_TRUE(choose(Basic(false, { 2, 3, 4, 102 }), "dwi.nii", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::NotTensor);
  EXPECT_FALSE(choice.assumed);
  h = Basic(false, { 2, 3, 4 });
  h.Put<std::int16_t>(68, nii::kIntentSymMatrix); // a matrix intent on one value a voxel
  ASSERT_TRUE(choose(h, "t.nii", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::NotTensor);
  EXPECT_TRUE(choice.assumed); // said in a warning
  EXPECT_NE(choice.reason.find("expected 6"), std::string::npos) << choice.reason;
  ASSERT_TRUE(choose(Basic(false, { 2, 3, 4, 3 }), "/d/dti_V1.nii.gz", nii::Layout::Auto));
  EXPECT_EQ(choice.layout, nii::Layout::EigenSet);
  EXPECT_FALSE(choose(Basic(false, { 2, 3, 4, 102 }), "dwi.nii", nii::Layout::UpperTriangle));
  EXPECT_NE(error.find("needs 6 values a voxel"), std::string::npos) << error;
  ASSERT_TRUE(Parse(Basic(false, { 2, 3, 4, 6 }), out, error));
  ASSERT_TRUE(
    nii::ChooseLayout(out, "t.nii", nii::Layout::Mrtrix, nii::Frame::FslVoxel, choice, error));
  EXPECT_EQ(choice.frame, nii::Frame::FslVoxel); // a set frame wins over the layout's
}

TEST(Nifti, FslFrameFlipsXWhenDeterminantPositive)
{
  Eigen::Matrix3d rotation =
    Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d a = rotation * Eigen::Vector3d(2, 2.5, 3).asDiagonal();
  ASSERT_GT(a.determinant(), 0);
  Eigen::Matrix3d expected = rotation;
  expected.col(0) *= -1;
  EXPECT_LT((nii::FrameToWorld(nii::Frame::FslVoxel, a) - expected).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::Matrix3d left = a;
  left.col(0) *= -1; // radiological storage: det < 0, no flip, the rotation keeps the mirror
  Eigen::Matrix3d mirrored = rotation;
  mirrored.col(0) *= -1;
  EXPECT_LT(
    (nii::FrameToWorld(nii::Frame::FslVoxel, left) - mirrored).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(nii::FrameToWorld(nii::Frame::World, a), Eigen::Matrix3d::Identity());
  // The polar rotation of a sheared matrix is orthogonal.
  Eigen::Matrix3d sheared = a;
  sheared(0, 1) += 0.3;
  const Eigen::Matrix3d r = nii::PolarRotation(sheared);
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Nifti, LayoutsReadTheRightEntries)
{
  // One voxel, six volumes 1..6: each layout puts them in its own places.
  const std::vector<float> six = { 1, 2, 3, 4, 5, 6 };
  for (bool swap : { false, true })
  {
    const std::string path = TempPath(swap ? "six_be.nii" : "six.nii");
    WriteFile(path, FileBytes(Basic(swap, { 1, 1, 1, 6 }), six));
    nii::Image image;
    std::string error;
    ASSERT_TRUE(image.ReadValues(path, 1e9, error)) << error;
    Eigen::Matrix3d lower, upper, mrtrix;
    lower << 1, 2, 4, 2, 3, 5, 4, 5, 6;  // xx xy yy xz yz zz
    upper << 1, 2, 3, 2, 4, 5, 3, 5, 6;  // xx xy xz yy yz zz
    mrtrix << 1, 4, 5, 4, 2, 6, 5, 6, 3; // xx yy zz xy xz yz
    EXPECT_EQ(nii::FileTensor(image, nii::Layout::LowerTriangle, 0), lower);
    EXPECT_EQ(nii::FileTensor(image, nii::Layout::UpperTriangle, 0), upper);
    EXPECT_EQ(nii::FileTensor(image, nii::Layout::Mrtrix, 0), mrtrix);
    std::remove(path.c_str());
  }
}

TEST(Nifti, ScalingAndTruncation)
{
  HeaderBytes h = Basic(false, { 2, 1, 1 });
  h.Put<float>(112, 0.5f);
  h.Put<float>(116, 10.0f);
  const std::string path = TempPath("scaled.nii");
  WriteFile(path, FileBytes(h, { 4, 8 }));
  nii::Image image;
  std::string error;
  ASSERT_TRUE(image.ReadValues(path, 1e9, error)) << error;
  EXPECT_TRUE(image.HasScaling());
  EXPECT_EQ(image.Value(1, 0), 14.0);
  EXPECT_EQ(image.Raw(1, 0), 8.0);
  // One value short: the header's claim is not in the file.
  std::vector<unsigned char> bytes = FileBytes(h, { 4, 8 });
  bytes.resize(bytes.size() - 4);
  WriteFile(path, bytes);
  EXPECT_FALSE(image.OpenHeader(path, error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  // The same as .nii.gz, short by one value and longer by one value: both refused.
  for (int extra : { -4, 4 })
  {
    std::vector<unsigned char> gzBytes = FileBytes(h, { 4, 8 });
    gzBytes.resize(gzBytes.size() + extra, 0);
    WriteFile(path, gzBytes);
    ASSERT_EQ(std::system(("gzip -f '" + path + "'").c_str()), 0);
    error.clear();
    ASSERT_TRUE(image.OpenHeader(path + ".gz", error)) << error;
    EXPECT_TRUE(image.IsCompressed());
    EXPECT_FALSE(image.ReadValues(path + ".gz", 1e9, error));
    EXPECT_NE(error.find(extra < 0 ? "truncated" : "longer"), std::string::npos) << error;
    std::remove((path + ".gz").c_str());
  }
  // A claim far beyond what the budget allows fails before anything is allocated.
  WriteFile(path, FileBytes(Basic(false, { 1000, 1000, 1000 }), { 1 }));
  ASSERT_EQ(std::system(("gzip -f '" + path + "'").c_str()), 0);
  EXPECT_FALSE(image.ReadValues(path + ".gz", 1e6, error));
  EXPECT_NE(error.find("available"), std::string::npos) << error;
  std::remove((path + ".gz").c_str());
}

TEST(Nifti, EigenSetRebuildsTheTensor)
{
  const Eigen::Matrix3d r =
    Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const double l[3] = { 1.7e-3, 0.5e-3, 0.2e-3 };
  const Eigen::Matrix3d expected =
    r * Eigen::Vector3d(l[0], l[1], l[2]).asDiagonal() * r.transpose();
  nii::Image images[6];
  std::string error;
  for (int k = 0; k < 6; ++k)
  {
    std::vector<float> values;
    if (k < 3)
      values = { static_cast<float>(r(0, k)), static_cast<float>(r(1, k)),
        static_cast<float>(r(2, k)) };
    else
      values = { static_cast<float>(l[k - 3]) };
    const std::string path = TempPath("eig" + std::to_string(k) + ".nii");
    WriteFile(path,
      FileBytes(Basic(false, k < 3 ? std::vector<int>{ 1, 1, 1, 3 } : std::vector<int>{ 1, 1, 1 }),
        values));
    ASSERT_TRUE(images[k].ReadValues(path, 1e9, error)) << error;
    std::remove(path.c_str());
  }
  const nii::Image* v[3] = { &images[0], &images[1], &images[2] };
  const nii::Image* lambda[3] = { &images[3], &images[4], &images[5] };
  EXPECT_LT((nii::EigenSetTensor(v, lambda, 0) - expected).cwiseAbs().maxCoeff(), 1e-9);
  v[2] = nullptr; // V3 = V1 x V2
  EXPECT_LT((nii::EigenSetTensor(v, lambda, 0) - expected).cwiseAbs().maxCoeff(), 1e-9);
  nii::EigenSetPaths paths;
  EXPECT_FALSE(nii::FindEigenSet(TempPath("absent_V1.nii"), paths, error));
  EXPECT_NE(error.find("absent_L1"), std::string::npos) << error;
}

TEST(Nifti, GuessCheckedAgainstValues)
{
  // 200 positive definite tensors with off-diagonals of both signs, in MRtrix3's order
  // (xx yy zz xy xz yz), in a file whose header makes Auto guess FSL's upper triangle.
  const int n = 200;
  std::vector<float> values(6 * n);
  for (int v = 0; v < n; ++v)
  {
    const double s = std::sin(0.37 * v), c = std::cos(0.53 * v);
    const float entries[6] = { 1.5f, 1.0f, 0.8f, static_cast<float>(0.3 * s),
      static_cast<float>(0.2 * c), static_cast<float>(-0.25 * s * c) };
    for (int k = 0; k < 6; ++k)
      values[k * n + v] = entries[k];
  }
  const std::string path = TempPath("mrtrix_order.nii");
  WriteFile(path, FileBytes(Basic(false, { n, 1, 1, 6 }), values));
  nii::Image image;
  std::string error;
  ASSERT_TRUE(image.ReadValues(path, 1e9, error)) << error;
  nii::LayoutChoice choice;
  ASSERT_TRUE(
    nii::ChooseLayout(image.GetHeader(), path, nii::Layout::Auto, nii::Frame::Auto, choice, error));
  ASSERT_EQ(choice.layout, nii::Layout::UpperTriangle);
  EXPECT_TRUE(nii::CheckGuessAgainstValues(image, nii::Frame::Auto, choice));
  EXPECT_EQ(choice.layout, nii::Layout::Mrtrix);
  EXPECT_EQ(choice.frame, nii::Frame::World);
  EXPECT_NE(choice.reason.find("diagonal first 100.0%"), std::string::npos) << choice.reason;
  // A choice that was not a guess is left alone.
  nii::LayoutChoice forced;
  forced.layout = nii::Layout::UpperTriangle;
  EXPECT_FALSE(nii::CheckGuessAgainstValues(image, nii::Frame::Auto, forced));
  EXPECT_EQ(forced.layout, nii::Layout::UpperTriangle);
  std::remove(path.c_str());
}

TEST(Nifti, ExtensionsBeforeTheValues)
{
  // vox_offset 400: an extension flag and 48 bytes of extension between header and values, in
  // a .nii and a .nii.gz; the values are read from the offset.
  HeaderBytes h = Basic(false, { 2, 1, 1 });
  h.Put<float>(108, 400.0f);
  h.bytes[348] = 1; // extension flag
  h.bytes.resize(400, 0xEE);
  const std::string path = TempPath("extension.nii");
  WriteFile(path, FileBytes(h, { 3.5f, -7.25f }));
  for (bool gz : { false, true })
  {
    if (gz)
      ASSERT_EQ(std::system(("gzip -f '" + path + "'").c_str()), 0);
    const std::string name = gz ? path + ".gz" : path;
    nii::Image image;
    std::string error;
    ASSERT_TRUE(image.ReadValues(name, 1e9, error)) << error;
    EXPECT_EQ(image.Value(0, 0), 3.5);
    EXPECT_EQ(image.Value(1, 0), -7.25);
  }
  std::remove((path + ".gz").c_str());
}
