#include "vtkDTIImplicitRegions.h"

#include <vtkBox.h>
#include <vtkCylinder.h>
#include <vtkHomogeneousTransform.h>
#include <vtkImplicitFunction.h>
#include <vtkMatrix4x4.h>
#include <vtkPVPlane.h>
#include <vtkPlane.h>
#include <vtkSphere.h>

#include <Eigen/LU>

#include <cmath>
#include <vector>

namespace dtivtk
{
namespace
{
using dti::Region;
using dti::Vector3;

bool LinearPart(vtkImplicitFunction* f, dti::Affine3& map, std::string& why)
{
  vtkAbstractTransform* t = f->GetTransform();
  if (!t)
  {
    return true; // identity
  }
  auto* h = vtkHomogeneousTransform::SafeDownCast(t);
  vtkMatrix4x4* m = h ? h->GetMatrix() : nullptr;
  if (!m || m->GetElement(3, 0) != 0.0 || m->GetElement(3, 1) != 0.0 ||
    m->GetElement(3, 2) != 0.0 || m->GetElement(3, 3) != 1.0)
  {
    why = std::string("its transform (") + t->GetClassName() +
      ") is not affine; expected a linear transform (rotation, scale, translation)";
    return false;
  }
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
      map.linear(r, c) = m->GetElement(r, c);
    map.translation[r] = m->GetElement(r, 3);
  }
  return true;
}

// The shape's own implicit function in local coordinates, up to a positive factor.
double LocalValue(const Region& r, const Vector3& x)
{
  switch (r.shape)
  {
    case dti::RegionShape::Box:
    {
      const Vector3 c = 0.5 * (r.lo + r.hi), half = 0.5 * (r.hi - r.lo);
      return ((x - c).cwiseAbs() - half).maxCoeff();
    }
    case dti::RegionShape::Sphere:
      return (x - r.center).squaredNorm() - r.radius * r.radius;
    case dti::RegionShape::Plane:
      return r.normal.dot(x - r.origin);
    case dti::RegionShape::Cylinder:
    {
      const Vector3 a = r.axis.normalized(), d = x - r.center;
      return (d - d.dot(a) * a).squaredNorm() - r.radius * r.radius;
    }
    case dti::RegionShape::Labels:
      break;
  }
  return 0.0;
}

// Points around the shape, in local coordinates: inside, near the boundary on both sides, far.
std::vector<Vector3> Landmarks(const Region& r)
{
  Vector3 c = Vector3::Zero(), size = Vector3::Ones();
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
  std::vector<Vector3> points;
  for (double scale : { 0.3, 0.7, 1.3, 2.5 })
    for (int k = 0; k < 27; ++k)
    {
      const Vector3 dir(k % 3 - 1.0, (k / 3) % 3 - 1.0, k / 9 - 1.0);
      points.push_back(c + scale * dir.cwiseProduct(size));
    }
  return points;
}

// FunctionValue of `f` agrees in sign with the region at every landmark that is not on the
// boundary: the conversion read the function as VTK evaluates it.
bool Agrees(vtkImplicitFunction* f, const Region& r, std::string& why)
{
  const Eigen::Matrix3d inverse = r.worldToLocal.linear.inverse();
  const std::vector<Vector3> landmarks = Landmarks(r);
  double scale = 0.0;
  for (const Vector3& x : landmarks)
    scale = std::max(scale, std::abs(LocalValue(r, x)));
  for (const Vector3& local : landmarks)
  {
    const double ours = LocalValue(r, local);
    if (!(std::abs(ours) > 1e-6 * scale))
      continue;
    Vector3 world = inverse * (local - r.worldToLocal.translation);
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

bool Shape(vtkImplicitFunction* f, Region& region, std::string& why)
{
  if (auto* box = vtkBox::SafeDownCast(f))
  {
    double b[6];
    box->GetBounds(b);
    region = Region::Box(Vector3(b[0], b[2], b[4]), Vector3(b[1], b[3], b[5]));
  }
  else if (auto* sphere = vtkSphere::SafeDownCast(f))
  {
    region = Region::Sphere(Vector3(sphere->GetCenter()), sphere->GetRadius());
  }
  else if (auto* plane = vtkPlane::SafeDownCast(f))
  {
    Vector3 origin(plane->GetOrigin()), normal(plane->GetNormal());
    if (auto* pv = vtkPVPlane::SafeDownCast(plane))
      origin += pv->GetOffset() * normal; // vtkPlane::Push, as vtkPVPlane evaluates it
    region = Region::Plane(origin, normal);
  }
  else if (auto* cylinder = vtkCylinder::SafeDownCast(f))
  {
    region = Region::Cylinder(
      Vector3(cylinder->GetCenter()), Vector3(cylinder->GetAxis()), cylinder->GetRadius());
  }
  else
  {
    why = std::string("it is a ") + f->GetClassName() +
      "; expected a Box, Sphere, Plane or Cylinder";
    return false;
  }
  return true;
}
} // namespace

bool RegionOf(vtkImplicitFunction* function, dti::Region& region, std::string& why)
{
  if (!Shape(function, region, why) || !LinearPart(function, region.worldToLocal, why))
    return false;
  why = region.Problem();
  if (!why.empty())
    return false;
  if (!(std::abs(region.worldToLocal.linear.determinant()) > 0.0))
  {
    why = "its transform is singular";
    return false;
  }
  return Agrees(function, region, why);
}

bool AddRegion(vtkImplicitFunction* function, const char* role, std::vector<dti::Region>& regions,
  std::string& why)
{
  if (!function)
    return true;
  dti::Region region;
  if (!RegionOf(function, region, why))
  {
    why = std::string(role) + " cannot be used: " + why;
    return false;
  }
  regions.push_back(region);
  return true;
}
} // namespace dtivtk
