// vtkDTIFiberSelectionRegions.cxx: implicit functions and label images as dti::Region
// (vtkDTIFiberSelectionRegions.h).
#include "vtkDTIFiberSelectionRegions.h"

#include <vtkAbstractTransform.h>
#include <vtkBox.h>
#include <vtkCylinder.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImplicitFunction.h>
#include <vtkLinearTransform.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkSMPTools.h>
#include <vtkSphere.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace dtivtk
{
namespace selection
{
namespace
{
dti::Vector3 Vector(const double v[3])
{
  return dti::Vector3(v[0], v[1], v[2]);
}

// The function's transform (applied to points before the function, as
// vtkImplicitFunction::FunctionValue does) as an affine map; identity without one.
bool TransformOf(vtkImplicitFunction* function, dti::Affine3& map, std::string& why)
{
  vtkAbstractTransform* transform = function->GetTransform();
  if (!transform)
  {
    return true;
  }
  auto* linear = vtkLinearTransform::SafeDownCast(transform);
  if (!linear)
  {
    why = std::string("its transform (") + transform->GetClassName() +
      ") is not linear; only affine transforms are supported";
    return false;
  }
  linear->Update();
  vtkMatrix4x4* m = linear->GetMatrix();
  if (m->GetElement(3, 0) != 0.0 || m->GetElement(3, 1) != 0.0 || m->GetElement(3, 2) != 0.0 ||
    m->GetElement(3, 3) != 1.0)
  {
    why = "its transform is projective (last matrix row not 0 0 0 1)";
    return false;
  }
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      map.linear(r, c) = m->GetElement(r, c);
    }
    map.translation[r] = m->GetElement(r, 3);
  }
  return true;
}

bool ShapeOf(vtkImplicitFunction* function, dti::Region& region, std::string& why)
{
  if (auto* box = vtkBox::SafeDownCast(function))
  {
    double b[6];
    box->GetBounds(b);
    region = dti::Region::Box(dti::Vector3(b[0], b[2], b[4]), dti::Vector3(b[1], b[3], b[5]));
  }
  else if (auto* sphere = vtkSphere::SafeDownCast(function))
  {
    region = dti::Region::Sphere(Vector(sphere->GetCenter()), sphere->GetRadius());
  }
  else if (auto* plane = vtkPlane::SafeDownCast(function))
  {
    // vtkPVPlane evaluates the plane pushed along its normal by its Offset: the origin it uses
    // is found from its own value at the stored origin (exactly the origin when no offset).
    const dti::Vector3 normal = Vector(plane->GetNormal());
    dti::Vector3 origin = Vector(plane->GetOrigin());
    double at[3] = { origin.x(), origin.y(), origin.z() };
    const double value = plane->EvaluateFunction(at);
    if (value != 0.0 && normal.squaredNorm() > 0.0)
    {
      origin -= (value / normal.squaredNorm()) * normal;
    }
    region = dti::Region::Plane(origin, normal);
  }
  else if (auto* cylinder = vtkCylinder::SafeDownCast(function))
  {
    region = dti::Region::Cylinder(
      Vector(cylinder->GetCenter()), Vector(cylinder->GetAxis()), cylinder->GetRadius());
  }
  else
  {
    why = std::string("the implicit function ") + function->GetClassName() +
      " is not supported (expected a Box, Sphere, Plane or Cylinder)";
    return false;
  }
  return true;
}

// World mm -> voxel indices (0 at the first voxel of the extent) of the image.
bool IndexMap(vtkImageData* image, dti::Affine3& map, std::string& why)
{
  const double* origin = image->GetOrigin();
  const double* spacing = image->GetSpacing();
  const int* extent = image->GetExtent();
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  if (vtkMatrix3x3* d = image->GetDirectionMatrix())
  {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        direction(r, c) = d->GetElement(r, c);
  }
  // world = origin + direction * diag(spacing) * structured index
  const Eigen::Matrix3d indexToWorld = direction * Vector(spacing).asDiagonal();
  const double det = indexToWorld.determinant();
  if (!std::isfinite(det) || det == 0.0)
  {
    std::ostringstream s;
    s << "the label image's geometry is singular (spacing " << spacing[0] << " " << spacing[1]
      << " " << spacing[2] << ", direction determinant " << direction.determinant() << ")";
    why = s.str();
    return false;
  }
  map.linear = indexToWorld.inverse();
  map.translation = -(map.linear * Vector(origin)) -
    dti::Vector3(extent[0], extent[2], extent[4]);
  return true;
}
// The shape's own implicit function in local coordinates, up to a positive factor.
double LocalValue(const dti::Region& r, const dti::Vector3& x)
{
  switch (r.shape)
  {
    case dti::RegionShape::Box:
    {
      const dti::Vector3 c = 0.5 * (r.lo + r.hi), half = 0.5 * (r.hi - r.lo);
      return ((x - c).cwiseAbs() - half).maxCoeff();
    }
    case dti::RegionShape::Sphere:
      return (x - r.center).squaredNorm() - r.radius * r.radius;
    case dti::RegionShape::Plane:
      return r.normal.dot(x - r.origin);
    case dti::RegionShape::Cylinder:
    {
      const dti::Vector3 a = r.axis.normalized(), d = x - r.center;
      return (d - d.dot(a) * a).squaredNorm() - r.radius * r.radius;
    }
    case dti::RegionShape::Labels:
      break;
  }
  return 0.0;
}

// Points around the shape, in local coordinates: inside, near the boundary on both sides, far.
std::vector<dti::Vector3> Landmarks(const dti::Region& r)
{
  dti::Vector3 c = dti::Vector3::Zero(), size = dti::Vector3::Ones();
  switch (r.shape)
  {
    case dti::RegionShape::Box:
      c = 0.5 * (r.lo + r.hi);
      size = (0.5 * (r.hi - r.lo)).cwiseMax(1e-3);
      break;
    case dti::RegionShape::Sphere:
    case dti::RegionShape::Cylinder:
      c = r.center;
      size.setConstant(std::max(r.radius, 1e-3));
      break;
    case dti::RegionShape::Plane:
      c = r.origin;
      break;
    case dti::RegionShape::Labels:
      break;
  }
  std::vector<dti::Vector3> points;
  for (double scale : { 0.3, 0.7, 1.3, 2.5 })
    for (int k = 0; k < 27; ++k)
    {
      const dti::Vector3 dir(k % 3 - 1.0, (k / 3) % 3 - 1.0, k / 9 - 1.0);
      points.push_back(c + scale * dir.cwiseProduct(size));
    }
  return points;
}

// FunctionValue of `f` agrees in sign with the region at every landmark that is not on the
// boundary: the conversion read the function as VTK evaluates it.
bool Agrees(vtkImplicitFunction* f, const dti::Region& r, std::string& why)
{
  const Eigen::Matrix3d inverse = r.worldToLocal.linear.inverse();
  const std::vector<dti::Vector3> landmarks = Landmarks(r);
  double scale = 0.0;
  for (const dti::Vector3& x : landmarks)
    scale = std::max(scale, std::abs(LocalValue(r, x)));
  for (const dti::Vector3& local : landmarks)
  {
    const double ours = LocalValue(r, local);
    if (!(std::abs(ours) > 1e-6 * scale))
      continue;
    dti::Vector3 world = inverse * (local - r.worldToLocal.translation);
    double x[3] = { world[0], world[1], world[2] };
    const double theirs = f->FunctionValue(x);
    if ((ours < 0.0) != (theirs < 0.0))
    {
      why = std::string("its function (") + f->GetClassName() +
        ") does not behave as the shape it claims to be; expected vtkBox, vtkSphere, vtkPlane "
        "or vtkCylinder semantics";
      return false;
    }
  }
  return true;
}
} // namespace

bool RegionFromFunction(vtkImplicitFunction* function, dti::Region& region, std::string& why)
{
  dti::Affine3 map;
  if (!ShapeOf(function, region, why) || !TransformOf(function, map, why))
  {
    return false;
  }
  region.worldToLocal = map;
  why = region.Problem();
  return why.empty() && Agrees(function, region, why);
}

vtkMTimeType LatestMTime(vtkMTimeType own, std::initializer_list<vtkImplicitFunction*> functions)
{
  for (vtkImplicitFunction* f : functions)
    if (f)
      own = std::max(own, f->GetMTime());
  return own;
}

bool LabelRegions(vtkImageData* image, const std::vector<double>& labels,
  std::vector<dti::Region>& regions, std::vector<double>& absent, std::string& why)
{
  regions.clear();
  absent.clear();
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  int dims[3];
  image->GetDimensions(dims);
  if (!scalars)
  {
    why = "the label image has no point scalars (expected one label value per voxel)";
    return false;
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    why = "the label image's scalars '" + std::string(scalars->GetName() ? scalars->GetName() : "") +
      "' have " + std::to_string(scalars->GetNumberOfComponents()) +
      " components, expected 1 (one label per voxel)";
    return false;
  }
  const vtkIdType voxels = image->GetNumberOfPoints();
  if (voxels <= 0 || scalars->GetNumberOfTuples() != voxels)
  {
    why = "the label image has " + std::to_string(voxels) + " voxels and " +
      std::to_string(scalars->GetNumberOfTuples()) + " label values";
    return false;
  }
  for (double label : labels)
  {
    if (!std::isfinite(label))
    {
      why = "a label value is not finite (" + std::to_string(label) + ")";
      return false;
    }
  }
  dti::Affine3 map;
  if (!IndexMap(image, map, why))
  {
    return false;
  }
  const std::size_t n = labels.size();
  std::vector<std::shared_ptr<std::vector<std::uint8_t>>> masks(n);
  std::vector<std::uint8_t*> data(n);
  for (std::size_t l = 0; l < n; ++l)
  {
    masks[l] = std::make_shared<std::vector<std::uint8_t>>(static_cast<std::size_t>(voxels), 0);
    data[l] = masks[l]->data();
  }
  // Voxel order is the image's point order (x fastest), as dti::Region::wanted expects.
  vtkSMPTools::For(0, voxels, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType v = begin; v < end; ++v)
    {
      const double value = scalars->GetComponent(v, 0);
      for (std::size_t l = 0; l < n; ++l)
        data[l][v] = value == labels[l] ? 1 : 0;
    }
  });
  for (std::size_t l = 0; l < n; ++l)
  {
    dti::Region region;
    region.shape = dti::RegionShape::Labels;
    region.worldToLocal = map;
    std::copy(dims, dims + 3, region.dims);
    region.wanted = masks[l];
    if (std::find(masks[l]->begin(), masks[l]->end(), 1) == masks[l]->end())
    {
      absent.push_back(labels[l]);
    }
    why = region.Problem();
    if (!why.empty())
    {
      return false;
    }
    regions.push_back(region);
  }
  return true;
}

namespace
{
// One region per function that is set, appended to `regions`; `role` names it in errors.
bool AddFunction(
  vtkImplicitFunction* function, const char* role, std::vector<dti::Region>& regions, std::string& why)
{
  if (!function)
  {
    return true;
  }
  dti::Region region;
  if (!RegionFromFunction(function, region, why))
  {
    why = std::string("the ") + role + " (" + function->GetClassName() + "): " + why;
    return false;
  }
  regions.push_back(region);
  return true;
}

std::string ListOf(const std::vector<double>& values)
{
  std::ostringstream s;
  for (std::size_t i = 0; i < values.size(); ++i)
    s << (i ? " " : "") << values[i];
  return s.str();
}

bool AddLabels(vtkImageData* image, const std::vector<double>& labels, const char* role,
  std::vector<dti::Region>& regions, std::string& why, std::string& warning)
{
  if (labels.empty())
  {
    return true;
  }
  std::vector<dti::Region> made;
  std::vector<double> absent;
  if (!LabelRegions(image, labels, made, absent, why))
  {
    return false;
  }
  if (!absent.empty())
  {
    warning += std::string(warning.empty() ? "" : " ") + "No voxel of the label image has the " +
      role + " " + ListOf(absent) + ".";
  }
  regions.insert(regions.end(), made.begin(), made.end());
  return true;
}
} // namespace

bool BuildRegionSet(vtkImplicitFunction* include, vtkImplicitFunction* exclude,
  vtkImplicitFunction* end, vtkImageData* labels, const std::vector<double>& includeLabels,
  const std::vector<double>& excludeLabels, dti::RegionSet& regions, std::string& why,
  std::string& warning)
{
  regions = dti::RegionSet();
  warning.clear();
  if (!AddFunction(include, "include region", regions.include, why) ||
    !AddFunction(exclude, "exclude region", regions.exclude, why) ||
    !AddFunction(end, "end region", regions.end, why))
  {
    return false;
  }
  const bool wantLabels = !includeLabels.empty() || !excludeLabels.empty();
  if (wantLabels && !labels)
  {
    why = "IncludeLabels or ExcludeLabels are set but no label image is connected (input "
          "'Labels')";
    return false;
  }
  if (labels && !wantLabels)
  {
    warning = "A label image is connected but IncludeLabels and ExcludeLabels are empty: it "
              "is not used.";
  }
  if (!AddLabels(labels, includeLabels, "include label", regions.include, why, warning) ||
    !AddLabels(labels, excludeLabels, "exclude label", regions.exclude, why, warning))
  {
    return false;
  }
  why = regions.Problem();
  return why.empty();
}
} // namespace selection
} // namespace dtivtk
