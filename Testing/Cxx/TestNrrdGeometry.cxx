// TestNrrdGeometry.cxx: the NRRD header interpretation of DTINrrdGeometry.h: axes, space
// directions, origin, centering, spaces, measurement frame, tensor rotation, DWI tables, and
// the rejection of inconsistent or absurd headers.
#include "DTIEigenSystem.h"
#include "DTINrrdGeometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace
{
using namespace dti::nrrd;

Axis SpaceAxis(std::size_t size, std::vector<double> direction)
{
  Axis a;
  a.size = size;
  a.kind = AxisKind::Space;
  a.centering = Centering::Cell;
  a.direction = std::move(direction);
  return a;
}

Axis ComponentAxis(std::size_t size, AxisKind kind)
{
  Axis a;
  a.size = size;
  a.kind = kind;
  return a;
}

// The helix of SlicerDMRI (helix-DTI.nhdr): masked tensors, RAS, anisotropic voxels, a
// non-identity measurement frame.
Header HelixHeader()
{
  Header h;
  h.space = Space::RAS;
  h.spaceDimension = 3;
  h.axes = { ComponentAxis(7, AxisKind::MaskedSymMatrix3D), SpaceAxis(64, { 3.125, 0, 0 }),
    SpaceAxis(32, { 0, 6.25, 0 }), SpaceAxis(16, { 0, 0, 12.5 }) };
  h.origin = { -98.4375, -96.875, -93.75 };
  h.measurementFrame = { { 0.428571, 0.857143, -0.285714 }, { -0.285714, 0.428571, 0.857143 },
    { 0.857143, -0.285714, 0.428571 } };
  return h;
}

Interpretation Ok(const Header& h, const Options& o = Options())
{
  Interpretation r;
  std::string error;
  EXPECT_TRUE(Interpret(h, o, r, error)) << error;
  return r;
}

std::string Fails(const Header& h, const Options& o = Options())
{
  Interpretation r;
  std::string error;
  EXPECT_FALSE(Interpret(h, o, r, error));
  EXPECT_FALSE(error.empty());
  return error;
}

Eigen::Vector3d PointOf(const Interpretation& r, double i, double j, double k)
{
  return r.origin + r.direction * r.spacing.cwiseProduct(Eigen::Vector3d(i, j, k));
}
} // namespace

TEST(NrrdGeometry, HelixLayoutAndGeometry)
{
  const Interpretation r = Ok(HelixHeader());
  EXPECT_EQ(r.componentAxis, 0);
  EXPECT_EQ(r.spatialAxes, (std::array<int, 3>{ { 1, 2, 3 } }));
  EXPECT_EQ(r.dimensions, (std::array<std::size_t, 3>{ { 64, 32, 16 } }));
  EXPECT_EQ(r.content, Content::MaskedSymmetricTensor);
  EXPECT_EQ(r.components, 7u);
  EXPECT_EQ(r.outputSpace, Space::RAS);
  EXPECT_TRUE((r.spacing - Eigen::Vector3d(3.125, 6.25, 12.5)).norm() < 1e-12);
  EXPECT_TRUE(r.direction.isIdentity(1e-12));
  // Space origin is the centre of the first sample whatever the centering.
  EXPECT_TRUE((r.origin - Eigen::Vector3d(-98.4375, -96.875, -93.75)).norm() < 1e-12);
  EXPECT_TRUE(r.hasMeasurementFrame);
  EXPECT_TRUE(r.measurementFrameApplied);
  // The frame vectors are the columns of M.
  EXPECT_NEAR(r.measurementFrame(1, 0), 0.857143, 1e-12);
  EXPECT_NEAR(r.measurementFrame(0, 1), -0.285714, 1e-12);
  EXPECT_TRUE(r.valueRotation.isApprox(r.measurementFrame, 1e-12));
}

TEST(NrrdGeometry, LpsBecomesRasAndFileSpaceIsKept)
{
  // ukf-synthetic single_tensor.nhdr: LPS, z step negative, list axis last, frame flips x, y.
  Header h;
  h.space = Space::LPS;
  h.spaceDimension = 3;
  h.axes = { SpaceAxis(70, { 1.6667, 0, 0 }), SpaceAxis(20, { 0, 1.6667, 0 }),
    SpaceAxis(5, { 0, 0, -1.7 }), ComponentAxis(82, AxisKind::List) };
  h.origin = { -119.169, -119.169, 71.4 };
  h.measurementFrame = { { -1, 0, 0 }, { 0, -1, 0 }, { 0, 0, 1 } };
  const Interpretation ras = Ok(h);
  EXPECT_EQ(ras.componentAxis, 3);
  EXPECT_EQ(ras.spatialAxes, (std::array<int, 3>{ { 0, 1, 2 } }));
  EXPECT_EQ(ras.content, Content::Components);
  EXPECT_EQ(ras.outputSpace, Space::RAS);
  // Voxel (i, j, k) is at LPS origin + steps; RAS negates x and y of that.
  for (int i : { 0, 69 })
    for (int k : { 0, 4 })
    {
      const Eigen::Vector3d lps(-119.169 + 1.6667 * i, -119.169 + 1.6667 * 3, 71.4 - 1.7 * k);
      const Eigen::Vector3d expected(-lps[0], -lps[1], lps[2]);
      EXPECT_LT((PointOf(ras, i, 3, k) - expected).norm(), 1e-9);
    }
  EXPECT_NEAR(ras.direction.determinant(), -1.0, 1e-12); // the z flip stays a flip
  // R = S M: the frame's x, y flip and LPS -> RAS cancel.
  EXPECT_TRUE(ras.valueRotation.isIdentity(1e-12));

  Options keep;
  keep.outputInRAS = false;
  const Interpretation file = Ok(h, keep);
  EXPECT_EQ(file.outputSpace, Space::LPS);
  EXPECT_LT((PointOf(file, 2, 3, 4) -
              Eigen::Vector3d(-119.169 + 2 * 1.6667, -119.169 + 3 * 1.6667, 71.4 - 4 * 1.7))
              .norm(),
    1e-9);
  EXPECT_TRUE(file.valueRotation.isApprox(Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()));
}

TEST(NrrdGeometry, LasNegatesXOnly)
{
  Header h;
  h.space = Space::LAS;
  h.spaceDimension = 3;
  h.axes = { SpaceAxis(4, { 2, 0, 0 }), SpaceAxis(4, { 0, 2, 0 }), SpaceAxis(4, { 0, 0, 2 }) };
  h.origin = { 1, 2, 3 };
  const Interpretation r = Ok(h);
  EXPECT_LT((PointOf(r, 1, 1, 1) - Eigen::Vector3d(-3, 4, 5)).norm(), 1e-12);
  EXPECT_EQ(r.content, Content::Scalar);
  EXPECT_EQ(r.componentAxis, -1);
}

TEST(NrrdGeometry, RotatedDirectionsPlaceEveryVoxel)
{
  // An oblique acquisition: directions rotated 30 degrees about z and 20 about x.
  const Eigen::Matrix3d rot =
    (Eigen::AngleAxisd(0.5235987755982988, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(0.3490658503988659, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
  const Eigen::Vector3d spacing(1.5, 2.0, 3.0);
  Header h;
  h.space = Space::LPS;
  h.spaceDimension = 3;
  for (int a = 0; a < 3; ++a)
  {
    const Eigen::Vector3d d = rot.col(a) * spacing[a];
    h.axes.push_back(SpaceAxis(5 + a, { d[0], d[1], d[2] }));
  }
  h.origin = { 10, -20, 30 };
  const Interpretation r = Ok(h);
  const Eigen::Matrix3d S = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 7; ++k)
    {
      const Eigen::Vector3d file =
        Eigen::Vector3d(10, -20, 30) + rot * spacing.cwiseProduct(Eigen::Vector3d(i, 2, k));
      EXPECT_LT((PointOf(r, i, 2, k) - S * file).norm(), 1e-9);
    }
  EXPECT_TRUE((r.direction.transpose() * r.direction).isIdentity(1e-12));
}

TEST(NrrdGeometry, PerAxisSpacingAndCentering)
{
  Header h; // no space: per-axis spacings and mins
  Axis x, y, z;
  x.size = 10;
  x.spacing = 2;
  x.min = 0;
  x.centering = Centering::Cell; // first sample centred half a voxel in
  y.size = 5;
  y.min = 1;
  y.max = 9;
  y.centering = Centering::Node; // 4 intervals over [1, 9]
  z.size = 3;
  z.spacing = -1.5; // a negative spacing is a flip
  h.axes = { x, y, z };
  const Interpretation r = Ok(h);
  EXPECT_FALSE(r.hasSpaceDirections);
  EXPECT_EQ(r.outputSpace, Space::Unknown);
  EXPECT_TRUE((r.spacing - Eigen::Vector3d(2, 2, 1.5)).norm() < 1e-12);
  EXPECT_LT((PointOf(r, 0, 0, 0) - Eigen::Vector3d(1, 1, 0)).norm(), 1e-12);
  EXPECT_LT((PointOf(r, 9, 4, 2) - Eigen::Vector3d(19, 9, -3)).norm(), 1e-12);
  EXPECT_NEAR(r.direction(2, 2), -1.0, 0);
}

TEST(NrrdGeometry, KindsChooseTheContent)
{
  struct Case
  {
    AxisKind kind;
    std::size_t size;
    Content content;
  } cases[] = { { AxisKind::SymMatrix3D, 6, Content::SymmetricTensor },
    { AxisKind::MaskedSymMatrix3D, 7, Content::MaskedSymmetricTensor },
    { AxisKind::Matrix3D, 9, Content::Tensor }, { AxisKind::MaskedMatrix3D, 10, Content::MaskedTensor },
    { AxisKind::Vector3, 3, Content::Vector3 }, { AxisKind::Gradient3, 3, Content::Vector3 },
    { AxisKind::Vector, 3, Content::Vector3 }, { AxisKind::Vector, 4, Content::Components },
    { AxisKind::RGBColor, 3, Content::Components }, { AxisKind::List, 5, Content::Components },
    { AxisKind::Scalar, 1, Content::Scalar }, { AxisKind::Stub, 1, Content::Scalar } };
  for (const Case& c : cases)
  {
    Header h = HelixHeader();
    h.axes[0] = ComponentAxis(c.size, c.kind);
    EXPECT_EQ(Ok(h).content, c.content) << KindName(c.kind);
  }
}

TEST(NrrdGeometry, WrongComponentCountsAndTwoDTensorsFail)
{
  Header h = HelixHeader();
  h.axes[0] = ComponentAxis(5, AxisKind::SymMatrix3D);
  EXPECT_NE(Fails(h).find("5 components, expected 6"), std::string::npos);
  h.axes[0] = ComponentAxis(5, AxisKind::MaskedSymMatrix3D);
  EXPECT_NE(Fails(h).find("expected 7"), std::string::npos);
  h.axes[0] = ComponentAxis(3, AxisKind::SymMatrix2D);
  EXPECT_NE(Fails(h).find("2-D tensors"), std::string::npos);
  h.axes[0] = ComponentAxis(4, AxisKind::Vector3);
  EXPECT_NE(Fails(h).find("expected 3"), std::string::npos);
}

TEST(NrrdGeometry, AbsurdOrInconsistentHeadersFail)
{
  {
    Header h = HelixHeader();
    h.axes[2].size = 0;
    EXPECT_NE(Fails(h).find("size 0"), std::string::npos);
  }
  for (double bad : { 0.0, 1e-9, 1e9, std::numeric_limits<double>::quiet_NaN(),
         std::numeric_limits<double>::infinity() })
  {
    Header h = HelixHeader();
    h.axes[1].direction = { bad, 0, 0 };
    Fails(h);
  }
  {
    Header h = HelixHeader(); // two parallel directions
    h.axes[2].direction = { 6.25, 0, 0 };
    EXPECT_NE(Fails(h).find("parallel"), std::string::npos);
  }
  {
    Header h = HelixHeader();
    h.origin = { 0, std::numeric_limits<double>::quiet_NaN(), 0 };
    EXPECT_NE(Fails(h).find("origin"), std::string::npos);
  }
  {
    Header h = HelixHeader(); // a frame that scales is not a frame
    h.measurementFrame[0] = { 2, 0, 0 };
    EXPECT_NE(Fails(h).find("orthonormal"), std::string::npos);
  }
  {
    Header h = HelixHeader();
    h.measurementFrame.pop_back();
    EXPECT_NE(Fails(h).find("measurement frame has 2 vectors"), std::string::npos);
  }
  {
    Header h = HelixHeader(); // two axes without space direction
    h.axes[3].direction.clear();
    EXPECT_NE(Fails(h).find("non-spatial"), std::string::npos);
  }
  {
    Header h = HelixHeader(); // a direction with the wrong number of coordinates
    h.axes[1].direction = { 1, 0 };
    EXPECT_NE(Fails(h).find("coordinates"), std::string::npos);
  }
  {
    Header h; // four domain axes, no way to tell the components
    h.axes.assign(4, Axis());
    for (Axis& a : h.axes)
      a.size = 2;
    EXPECT_NE(Fails(h).find("4 spatial axes"), std::string::npos);
  }
  {
    Header h; // too many voxels: rejected before anything is allocated
    h.axes.assign(3, Axis());
    for (Axis& a : h.axes)
      a.size = std::size_t{ 1 } << 20;
    EXPECT_NE(Fails(h).find("voxels"), std::string::npos);
  }
  {
    Header h;
    EXPECT_NE(Fails(h).find("no axes"), std::string::npos);
  }
}

TEST(NrrdGeometry, TwoSpatialAxesArePadded)
{
  Header h;
  h.space = Space::RAS;
  h.spaceDimension = 3;
  h.axes = { SpaceAxis(8, { 0, 1, 0 }), SpaceAxis(6, { 0, 0, 2 }) };
  const Interpretation r = Ok(h);
  EXPECT_EQ(r.dimensions, (std::array<std::size_t, 3>{ { 8, 6, 1 } }));
  EXPECT_EQ(r.spatialAxes[2], -1);
  EXPECT_NEAR(r.direction.determinant(), 1.0, 1e-12);
  EXPECT_LT((r.direction.col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
}

TEST(NrrdGeometry, TimeSpaceDropsTime)
{
  Header h;
  h.space = Space::LPST;
  h.spaceDimension = 4;
  h.axes = { SpaceAxis(4, { 1, 0, 0, 0 }), SpaceAxis(4, { 0, 1, 0, 0 }),
    SpaceAxis(4, { 0, 0, 1, 0 }), SpaceAxis(10, { 0, 0, 0, 2.5 }) };
  h.origin = { 1, 1, 1, 0 };
  const Interpretation r = Ok(h);
  EXPECT_EQ(r.componentAxis, 3); // the time axis holds the components
  EXPECT_EQ(r.outputSpace, Space::RAS);
  EXPECT_LT((r.origin - Eigen::Vector3d(-1, -1, 1)).norm(), 1e-12);
  h.axes[0].direction = { 1, 0, 0, 1 };
  EXPECT_NE(Fails(h).find("mixes space and time"), std::string::npos);
}

TEST(NrrdGeometry, TensorRotationIsMDMTransposed)
{
  // A tensor along x in the measurement frame M lies along M's first column in the world.
  const Interpretation r = Ok(HelixHeader());
  const double nrrd6[7] = { 0.75, 1.7e-3, 0, 0, 0.3e-3, 0, 0.2e-3 };
  double out[9];
  double mask = 0;
  ConvertTensor(nrrd6, Content::MaskedSymmetricTensor, r.valueRotation, out, mask);
  EXPECT_EQ(mask, 0.75);
  dti::Tensor d;
  for (int i = 0; i < 9; ++i)
    d(i / 3, i % 3) = out[i];
  EXPECT_EQ(d, d.transpose()); // exactly symmetric
  const dti::EigenSystem es = dti::ComputeEigenSystem(d);
  const Eigen::Vector3d expected = r.measurementFrame.col(0).normalized();
  EXPECT_GT(std::abs(es.vectors.col(0).dot(expected)), 1 - 1e-9);
  EXPECT_NEAR(es.values[0], 1.7e-3, 1.7e-3 * 1e-5); // M is orthonormal to its 6 printed digits
  // Rows instead of columns (the transposed parse of ukftractography#134) gives another axis.
  const Eigen::Vector3d wrong = r.measurementFrame.row(0).transpose().normalized();
  EXPECT_LT(std::abs(es.vectors.col(0).dot(wrong)), 0.9);
}

TEST(NrrdGeometry, FullMatrixKeepsItsOrder)
{
  const double values[9] = { 1, 2, 3, 4, 5, 6, 7, 8, 9 };
  double out[9];
  double mask;
  ConvertTensor(values, Content::Tensor, Eigen::Matrix3d::Identity(), out, mask);
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(out[i], values[i]);
  EXPECT_EQ(mask, 1.0);
  // A 90 degree turn about z takes x to y: D' = R D R^T, so D'yy = Dxx.
  Eigen::Matrix3d rz;
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  ConvertTensor(values, Content::Tensor, rz, out, mask);
  Eigen::Matrix3d d;
  d << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const Eigen::Matrix3d expected = rz * d * rz.transpose();
  for (int i = 0; i < 9; ++i)
    EXPECT_DOUBLE_EQ(out[i], expected(i / 3, i % 3));
  EXPECT_EQ(out[4], 1.0); // D'yy = Dxx
}

TEST(NrrdGeometry, DwiTable)
{
  std::vector<std::pair<std::string, std::string>> kv = { { "modality", "DWMRI" },
    { "DWMRI_b-value", "1000" }, { "DWMRI_gradient_0000", "0 0 0" },
    { "DWMRI_gradient_0001", "1 0 0" }, { "DWMRI_gradient_0002", " 0 0.5 0" } };
  DwiTable t;
  std::string error;
  ASSERT_EQ(ParseDwi(kv, 3, t, error), DwiStatus::Ok) << error;
  EXPECT_EQ(t.bValue, 1000);
  ASSERT_EQ(t.gradients.size(), 3u);
  EXPECT_EQ(t.bValues[0], 0);
  EXPECT_EQ(t.bValues[1], 1000);
  EXPECT_EQ(t.bValues[2], 250); // b (|g| / max |g|)^2
  EXPECT_EQ(t.gradients[2], Eigen::Vector3d(0, 1, 0)); // unit directions
  EXPECT_EQ(t.gradients[0], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(ParseDwi(kv, 4, t, error), DwiStatus::Error);
  EXPECT_NE(error.find("no gradient for volume 3"), std::string::npos);
  EXPECT_EQ(ParseDwi(kv, 2, t, error), DwiStatus::Error);

  // Gradients longer than 1 (helix-DWI.nhdr: (1, 1, 0) ...) scale to the longest one.
  auto helix = kv;
  helix[3].second = "1 1 0";
  helix[4].second = "0 -1 1";
  ASSERT_EQ(ParseDwi(helix, 3, t, error), DwiStatus::Ok) << error;
  EXPECT_DOUBLE_EQ(t.bValues[1], 1000);
  EXPECT_DOUBLE_EQ(t.bValues[2], 1000);
  EXPECT_NEAR(t.gradients[1].norm(), 1.0, 1e-15);

  // DWMRI_NEX repeats a gradient for the following volumes.
  auto nex = kv;
  nex.push_back({ "DWMRI_NEX_0002", "3" });
  ASSERT_EQ(ParseDwi(nex, 5, t, error), DwiStatus::Ok) << error;
  EXPECT_EQ(t.gradients[4], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(t.bValues[4], 250);

  auto bad = kv;
  bad[3].second = "1 nan 0";
  EXPECT_EQ(ParseDwi(bad, 3, t, error), DwiStatus::Error);
  bad = kv;
  bad[1].second = "-5";
  EXPECT_EQ(ParseDwi(bad, 3, t, error), DwiStatus::Error);
  bad = kv;
  bad.erase(bad.begin() + 1);
  EXPECT_EQ(ParseDwi(bad, 3, t, error), DwiStatus::Error);
  EXPECT_EQ(ParseDwi({ { "modality", "fMRI" } }, 3, t, error), DwiStatus::NotDwi);
  EXPECT_EQ(ParseDwi({}, 3, t, error), DwiStatus::NotDwi);
}
