#include "vtkDTIPhantomSource.h"

#include "DTIPhantom.h"
#include "vtkDTIArrayMemory.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTIParallel.h"

#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSMPTools.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <string>

vtkStandardNewMacro(vtkDTIPhantomSource);

namespace
{
// Above this many voxels (7.2 GB of tensors) a request is taken for a typo, not a wish.
constexpr double kMaximumVoxels = 1.0e8;

bool Finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
}

vtkDTIPhantomSource::vtkDTIPhantomSource()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

bool vtkDTIPhantomSource::CheckParameters()
{
  if (this->Pattern < 0 || this->Pattern >= dti::phantom::kPatternCount)
  {
    vtkErrorMacro("Pattern " << this->Pattern << " is unknown: expected 0 to "
                             << dti::phantom::kPatternCount - 1 << ".");
    return false;
  }
  const int* n = this->Dimensions;
  if (n[0] < 1 || n[1] < 1 || n[2] < 1 ||
    double(n[0]) * double(n[1]) * double(n[2]) > kMaximumVoxels)
  {
    vtkErrorMacro("Dimensions " << n[0] << " x " << n[1] << " x " << n[2]
                                << " are not possible: expected at least 1 voxel per axis and "
                                << "at most " << kMaximumVoxels << " voxels in all.");
    return false;
  }
  const double* s = this->Spacing;
  if (!Finite3(s) || s[0] <= 0 || s[1] <= 0 || s[2] <= 0)
  {
    vtkErrorMacro("Spacing (" << s[0] << ", " << s[1] << ", " << s[2]
                              << ") is not possible: expected finite values > 0 (mm).");
    return false;
  }
  const double* l = this->BundleEigenvalues;
  if (!Finite3(l) || !(l[0] >= l[1] && l[1] >= l[2] && l[2] >= 0.0))
  {
    vtkErrorMacro("BundleEigenvalues (" << l[0] << ", " << l[1] << ", " << l[2]
                                        << ") are not possible: expected finite "
                                        << "l1 >= l2 >= l3 >= 0 (mm^2/s).");
    return false;
  }
  const double* d = this->BundleDirection;
  if (!Finite3(d) || d[0] * d[0] + d[1] * d[1] + d[2] * d[2] == 0.0)
  {
    vtkErrorMacro("BundleDirection (" << d[0] << ", " << d[1] << ", " << d[2]
                                      << ") is not a direction: expected a finite, non-zero "
                                      << "vector.");
    return false;
  }
  struct Bounded
  {
    const char* name;
    double value, low, high;
    bool highOpen;
  };
  const Bounded scalars[] = {
    { "MeanDiffusivity", this->MeanDiffusivity, 0.0, 1.0e30, false },
    { "MinimumLinearity", this->MinimumLinearity, 0.0, 1.0, true },
    { "HelixPitch", this->HelixPitch, 1.0e-12, 1.0e30, false },
    { "BackgroundDiffusivity", this->BackgroundDiffusivity, 0.0, 1.0e30, false },
    { "NoiseLevel", this->NoiseLevel, 0.0, 1.0e3, false },
  };
  for (const Bounded& b : scalars)
  {
    const bool inside =
      std::isfinite(b.value) && b.value >= b.low && (b.highOpen ? b.value < b.high : b.value <= b.high);
    if (!inside)
    {
      vtkErrorMacro(<< b.name << " = " << b.value << " is out of range: expected a value in ["
                    << b.low << ", " << b.high << (b.highOpen ? ")." : "]."));
      return false;
    }
  }
  if (this->NoiseSeed < 0)
  {
    vtkErrorMacro("NoiseSeed = " << this->NoiseSeed << " is negative: expected >= 0.");
    return false;
  }
  return true;
}

namespace
{
dti::phantom::Parameters MakeParameters(vtkDTIPhantomSource* self)
{
  dti::phantom::Parameters p;
  p.pattern = static_cast<dti::phantom::Pattern>(self->GetPattern());
  const int* n = self->GetDimensions();
  const double* s = self->GetSpacing();
  const double* l = self->GetBundleEigenvalues();
  const double* d = self->GetBundleDirection();
  for (int a = 0; a < 3; ++a)
  {
    p.dimensions[a] = n[a];
    p.spacing[a] = s[a];
    p.bundleEigenvalues[a] = l[a];
    p.bundleDirection[a] = d[a];
  }
  p.trace = 3.0 * self->GetMeanDiffusivity();
  p.minimumLinearity = self->GetMinimumLinearity();
  p.helixPitch = self->GetHelixPitch();
  p.background = self->GetBackground();
  p.backgroundDiffusivity = self->GetBackgroundDiffusivity();
  p.noiseLevel = self->GetNoiseLevel();
  p.noiseSeed = static_cast<std::uint64_t>(self->GetNoiseSeed());
  return p;
}
}

int vtkDTIPhantomSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  int extent[6] = { 0, 0, 0, 0, 0, 0 };
  double origin[3] = { 0, 0, 0 };
  double spacing[3] = { 1, 1, 1 };
  if (this->CheckParameters())
  {
    const dti::phantom::Parameters p = MakeParameters(this);
    const std::array<double, 3> o = dti::phantom::Origin(p);
    for (int a = 0; a < 3; ++a)
    {
      extent[2 * a + 1] = this->Dimensions[a] - 1;
      origin[a] = o[a];
      spacing[a] = this->Spacing[a];
    }
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_DOUBLE, 9);
  return 1;
}

int vtkDTIPhantomSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  output->Initialize();
  if (!this->CheckParameters())
  {
    return 0;
  }
  const dti::phantom::Parameters p = MakeParameters(this);
  const std::array<double, 3> origin = dti::phantom::Origin(p);
  output->SetDimensions(this->Dimensions);
  output->SetSpacing(this->Spacing);
  output->SetOrigin(origin.data());

  const vtkIdType nx = this->Dimensions[0], ny = this->Dimensions[1], nz = this->Dimensions[2];
  // Up to 1e8 voxels are allowed, 7.2 GB of tensors: what cannot fit is refused before it is
  // allocated, and a failed allocation is an error (VTK's own allocation aborts the process).
  const double bytes = 72.0 * static_cast<double>(nx * ny * nz);
  std::string why;
  if (!dtivtk::FitsMemoryBudget(bytes,
        "Dimensions " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
          std::to_string(nz) + " (9 doubles per voxel)",
        why))
  {
    vtkErrorMacro(<< why << ". Lower Dimensions.");
    output->Initialize();
    return 0;
  }
  vtkNew<vtkDoubleArray> tensors;
  tensors->SetName("Tensors");
  tensors->SetNumberOfComponents(9);
  try
  {
    dtivtk::AllocateTuples(tensors, nx * ny * nz);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro(<< "Out of memory: Dimensions " << nx << " x " << ny << " x " << nz << " need "
                  << dtivtk::FormatBytes(bytes) << " of tensors. Lower Dimensions.");
    output->Initialize();
    return 0;
  }
  double* out = tensors->GetPointer(0);

  // Rows of voxels in blocks (about 20 slabs of z slices), each filled in parallel. The result
  // does not depend on the split (every voxel is a pure function of its index).
  const vtkIdType rows = static_cast<vtkIdType>(ny) * nz;
  dtivtk::Blocks slabs;
  slabs.count = std::min<vtkIdType>(nz, 20);
  dtivtk::ForBlocks(this, rows, slabs, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType row = begin; row < end; ++row)
    {
      const int j = static_cast<int>(row % ny), k = static_cast<int>(row / ny);
      for (int i = 0; i < nx; ++i)
      {
        const dti::Tensor d = dti::phantom::VoxelTensor(p, i, j, k);
        dti::WriteTensor(d, dti::ComponentOrder::Vtk9, out + 9 * (row * nx + i));
      }
    }
  });
  output->GetPointData()->SetTensors(tensors);
  return 1;
}

void vtkDTIPhantomSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Pattern: " << this->Pattern << "\n";
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Spacing: " << this->Spacing[0] << " " << this->Spacing[1] << " "
     << this->Spacing[2] << "\n";
  os << indent << "MeanDiffusivity: " << this->MeanDiffusivity << "\n";
  os << indent << "BundleEigenvalues: " << this->BundleEigenvalues[0] << " "
     << this->BundleEigenvalues[1] << " " << this->BundleEigenvalues[2] << "\n";
  os << indent << "MinimumLinearity: " << this->MinimumLinearity << "\n";
  os << indent << "HelixPitch: " << this->HelixPitch << "\n";
  os << indent << "BundleDirection: " << this->BundleDirection[0] << " "
     << this->BundleDirection[1] << " " << this->BundleDirection[2] << "\n";
  os << indent << "Background: " << this->Background << "\n";
  os << indent << "BackgroundDiffusivity: " << this->BackgroundDiffusivity << "\n";
  os << indent << "NoiseLevel: " << this->NoiseLevel << "\n";
  os << indent << "NoiseSeed: " << this->NoiseSeed << "\n";
}
