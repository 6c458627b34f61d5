#include "vtkDTITensorMeasures.h"

#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "vtkDTIParallel.h"
#include "vtkDTITensorArrays.h"

#include <vtkCellData.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkDTITensorMeasures);

namespace
{
// The arrays switched on, as raw pointers into freshly allocated VTK arrays (null when off).
struct Outputs
{
  double* eigenvalues = nullptr;
  double* e[3] = { nullptr, nullptr, nullptr };
  double* fa = nullptr;
  double* ra = nullptr;
  double* cl = nullptr;
  double* cp = nullptr;
  double* cs = nullptr;
  double* normalized = nullptr;
  double* md = nullptr;
  unsigned char* color = nullptr;
  unsigned char* status = nullptr;
};

// How many tensors of each kind of trouble one thread met.
using Counts = std::array<vtkIdType, 3>; // non-finite, non-positive, zero

void Store3(double* out, vtkIdType i, const dti::Vector3& v)
{
  out[3 * i] = v[0];
  out[3 * i + 1] = v[1];
  out[3 * i + 2] = v[2];
}
}

vtkDTITensorMeasures::vtkDTITensorMeasures()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::TENSORS);
}

vtkDataArray* vtkDTITensorMeasures::SelectTensors(
  vtkInformationVector** inputVector, vtkDataSet* input, int& association)
{
  association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* selected = this->GetInputArrayToProcess(0, inputVector, association);
  const dtivtk::TensorChoice c = dtivtk::ChooseTensors(selected, association,
    this->GetInputArrayInformation(0), input, true, dtivtk::MissingTensors::Fail);
  if (!c.warning.empty())
    vtkWarningMacro(<< c.warning);
  association = c.association;
  return c.array;
}

namespace
{
// Measures of tuples [begin, end): pure functions of the input, so threads do not matter.
struct MeasureWork
{
  vtkDataArray* Tensors;
  dti::ComponentOrder Order;
  dti::EigenSolver Solver;
  Outputs Out;
  vtkSMPThreadLocal<Counts>& TroubleCounts;

  void operator()(vtkIdType begin, vtkIdType end) const
  {
    Counts& c = this->TroubleCounts.Local();
    const Outputs& out = this->Out;
    for (vtkIdType i = begin; i < end; ++i)
    {
      const dti::EigenSystem es =
        dti::ComputeEigenSystem(dtivtk::ReadTensor(this->Tensors, i, this->Order), this->Solver);
      const dti::Measures m = dti::ComputeMeasures(es.values);
      unsigned char status = dtivtk::StatusOk;
      if (!es.Valid())
      {
        status = dtivtk::StatusNonFinite;
        ++c[0];
      }
      else if (es.status == dti::EigenStatus::Zero)
      {
        status = dtivtk::StatusZero;
        ++c[2];
      }
      else if (m.nonPositive) // negative beyond rounding (dti::IsNegativeEigenvalue)
      {
        status = dtivtk::StatusNonPositive;
        ++c[1];
      }
      if (out.eigenvalues)
        Store3(out.eigenvalues, i, es.values);
      for (int v = 0; v < 3; ++v)
      {
        if (out.e[v])
        {
          // A non-finite tensor has no frame: write zero vectors rather than the identity.
          Store3(out.e[v], i, es.Valid() ? dti::Vector3(es.vectors.col(v)) : dti::Vector3::Zero());
        }
      }
      if (out.fa)
        out.fa[i] = m.fa;
      if (out.ra)
        out.ra[i] = m.ra;
      if (out.cl)
        out.cl[i] = m.cl;
      if (out.cp)
        out.cp[i] = m.cp;
      if (out.cs)
        out.cs[i] = m.cs;
      if (out.normalized)
        Store3(out.normalized, i, m.normalized);
      if (out.md)
        out.md[i] = es.Valid() ? m.md : 0.0;
      if (out.color)
      {
        const dti::Vector3 e1 = es.vectors.col(0);
        for (int k = 0; k < 3; ++k)
        {
          const double value = es.Valid() ? 255.0 * m.fa * std::abs(e1[k]) : 0.0;
          out.color[3 * i + k] =
            static_cast<unsigned char>(std::lround(std::min(255.0, std::max(0.0, value))));
        }
      }
      if (out.status)
        out.status[i] = status;
    }
  }
};
} // namespace

int vtkDTITensorMeasures::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkDataSet* output = vtkDataSet::GetData(outputVector, 0);
  if (!input || !output)
  {
    vtkErrorMacro("Expected a vtkDataSet on input and output.");
    return 0;
  }
  output->ShallowCopy(input);

  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkDataArray* tensors = this->SelectTensors(inputVector, input, association);
  std::string why;
  if (!dtivtk::CheckTensorArray(tensors, why))
  {
    vtkErrorMacro("Cannot compute tensor measures: " << why << ".");
    return 0;
  }
  if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS &&
    association != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    vtkErrorMacro("The tensor array '" << tensors->GetName()
                                       << "' is neither a point nor a cell array.");
    return 0;
  }
  vtkDataSetAttributes* attributes = association == vtkDataObject::FIELD_ASSOCIATION_POINTS
    ? static_cast<vtkDataSetAttributes*>(output->GetPointData())
    : static_cast<vtkDataSetAttributes*>(output->GetCellData());
  const vtkIdType n = tensors->GetNumberOfTuples();

  Outputs out;
  auto addDouble = [&](bool on, const char* name, int components) -> double* {
    if (!on)
    {
      return nullptr;
    }
    vtkNew<vtkDoubleArray> array;
    array->SetName(name);
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(n);
    attributes->AddArray(array);
    return array->GetPointer(0);
  };
  auto addBytes = [&](bool on, const char* name, int components) -> unsigned char* {
    if (!on)
    {
      return nullptr;
    }
    vtkNew<vtkUnsignedCharArray> array;
    array->SetName(name);
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(n);
    attributes->AddArray(array);
    return array->GetPointer(0);
  };
  out.eigenvalues = addDouble(this->ComputeEigenvalues, dtivtk::kEigenvalues, 3);
  out.e[0] = addDouble(this->ComputeE1, dtivtk::kE1, 3);
  out.e[1] = addDouble(this->ComputeE2, dtivtk::kE2, 3);
  out.e[2] = addDouble(this->ComputeE3, dtivtk::kE3, 3);
  out.fa = addDouble(this->ComputeFA, dtivtk::kFA, 1);
  out.ra = addDouble(this->ComputeRA, dtivtk::kRA, 1);
  out.cl = addDouble(this->ComputeCl, dtivtk::kCl, 1);
  out.cp = addDouble(this->ComputeCp, dtivtk::kCp, 1);
  out.cs = addDouble(this->ComputeCs, dtivtk::kCs, 1);
  out.normalized =
    addDouble(this->ComputeNormalizedEigenvalues, dtivtk::kNormalizedEigenvalues, 3);
  out.md = addDouble(this->ComputeMeanDiffusivity, dtivtk::kMeanDiffusivity, 1);
  out.color = addBytes(this->ComputeDirectionColor, dtivtk::kDirectionColor, 3);
  out.status = addBytes(this->ComputeTensorStatus, dtivtk::kTensorStatus, 1);

  vtkSMPThreadLocal<Counts> counts(Counts{ { 0, 0, 0 } });
  const MeasureWork work{ tensors, dtivtk::TensorOrder(tensors), dti::DefaultEigenSolver(), out,
    counts };

  // Every tuple is a pure function of its input, so the output is independent of threads.
  dtivtk::ForBlocks(this, n, dtivtk::Blocks::Of(n, 100000), work);

  Counts total = { 0, 0, 0 };
  for (const Counts& c : counts)
  {
    for (int k = 0; k < 3; ++k)
      total[k] += c[k];
  }
  if (total[0] > 0)
  {
    vtkWarningMacro(<< total[0] << " of " << n << " tensors in '" << tensors->GetName()
                    << "' have NaN or Inf entries: their measures, eigenvalues and eigenvectors "
                    << "are set to 0 (TensorStatus = 3 marks them).");
  }
  if (total[1] > 0)
  {
    vtkWarningMacro(<< total[1] << " of " << n << " tensors in '" << tensors->GetName()
                    << "' have negative eigenvalues (beyond rounding): the measures use them "
                    << "clamped at 0 (TensorStatus = 1 marks them).");
  }
  return 1;
}

void vtkDTITensorMeasures::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ComputeEigenvalues: " << this->ComputeEigenvalues << "\n";
  os << indent << "ComputeE1/E2/E3: " << this->ComputeE1 << " " << this->ComputeE2 << " "
     << this->ComputeE3 << "\n";
  os << indent << "ComputeFA: " << this->ComputeFA << "\n";
  os << indent << "ComputeRA: " << this->ComputeRA << "\n";
  os << indent << "ComputeCl/Cp/Cs: " << this->ComputeCl << " " << this->ComputeCp << " "
     << this->ComputeCs << "\n";
  os << indent << "ComputeNormalizedEigenvalues: " << this->ComputeNormalizedEigenvalues << "\n";
  os << indent << "ComputeMeanDiffusivity: " << this->ComputeMeanDiffusivity << "\n";
  os << indent << "ComputeDirectionColor: " << this->ComputeDirectionColor << "\n";
  os << indent << "ComputeTensorStatus: " << this->ComputeTensorStatus << "\n";
}
