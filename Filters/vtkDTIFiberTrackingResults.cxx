// vtkDTIFiberTrackingResults.cxx: what vtkDTIFiberTracking writes after tracking: the eigen
// outputs of the fiber points, the field-data statistics, the warning when no fiber is kept.
#include "vtkDTIFiberTracking.h"

#include "DTIEigenSystem.h"
#include "DTIMeasures.h"
#include "DTITracker.h"
#include "vtkDTIFiberOutput.h"
#include "vtkDTITensorArrays.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImplicitFunction.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>

#include <chrono>
#include <sstream>
#include <vector>

void vtkDTIFiberTracking::WriteEigenOutputs(const dtivtk::FiberOutput& fibers, vtkPolyData* output)
{
  if (!this->EigenOutputs())
    return;
  // Full eigen-analysis of each point's tensor, frames made sign-continuous along each fiber,
  // in the output's precision.
  const vtkIdType points = fibers.PointCount();
  vtkPointData* pd = output->GetPointData();
  const int type = this->OutputPrecision == DOUBLE_PRECISION ? VTK_DOUBLE : VTK_FLOAT;
  auto make = [&](bool on, const char* name, int components) -> vtkDataArray* {
    if (!on)
      return nullptr;
    vtkSmartPointer<vtkDataArray> a = vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(type));
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(points);
    pd->AddArray(a);
    return a;
  };
  vtkDataArray* values = make(this->ComputeEigenvalues, dtivtk::kEigenvalues, 3);
  vtkDataArray* e[3] = { make(this->ComputeE1, dtivtk::kE1, 3),
    make(this->ComputeE2, dtivtk::kE2, 3), make(this->ComputeE3, dtivtk::kE3, 3) };
  vtkDataArray* cl = make(this->ComputeCl, dtivtk::kCl, 1);
  vtkDataArray* cp = make(this->ComputeCp, dtivtk::kCp, 1);
  vtkDataArray* cs = make(this->ComputeCs, dtivtk::kCs, 1);
  vtkDataArray* normalized =
    make(this->ComputeNormalizedEigenvalues, dtivtk::kNormalizedEigenvalues, 3);
  const std::vector<vtkIdType>& offsets = fibers.FiberOffsets();
  vtkSMPTools::For(0, fibers.FiberCount(), [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType f = begin; f < end; ++f)
    {
      Eigen::Matrix3d previous = Eigen::Matrix3d::Identity();
      for (vtkIdType i = offsets[f]; i < offsets[f + 1]; ++i)
      {
        double t[6];
        fibers.Tensor(i, t);
        const dti::EigenSystem es =
          dti::ComputeEigenSystem(dti::ReadTensor(t, dti::ComponentOrder::Vtk6));
        Eigen::Matrix3d frame = es.vectors;
        if (i > offsets[f])
          dti::AlignFrame(frame, previous);
        previous = frame;
        const dti::Measures m = dti::ComputeMeasures(es.values);
        for (int c = 0; c < 3; ++c)
        {
          if (values)
            values->SetComponent(i, c, es.values[c]);
          for (int v = 0; v < 3; ++v)
            if (e[v])
              e[v]->SetComponent(i, c, frame(c, v));
          if (normalized)
            normalized->SetComponent(i, c, m.normalized[c]);
        }
        if (cl)
          cl->SetComponent(i, 0, m.cl);
        if (cp)
          cp->SetComponent(i, 0, m.cp);
        if (cs)
          cs->SetComponent(i, 0, m.cs);
      }
    }
  });
}

void vtkDTIFiberTracking::WriteStatistics(const dtivtk::FiberOutput& fibers, vtkIdType seedCount,
  const dti::TrackingParameters& p, double trackingTime,
  std::chrono::steady_clock::time_point start, vtkPolyData* output)
{
  vtkFieldData* fd = output->GetFieldData();
  auto scalar = [fd](const char* name, double value) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fd->AddArray(a);
  };
  scalar("TrackingTime", trackingTime);
  scalar("TotalTime",
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  scalar("NumberOfSeeds", static_cast<double>(seedCount));
  scalar("NumberOfSteps", static_cast<double>(fibers.steps));
  scalar("ShortFibers", static_cast<double>(fibers.shortFibers));
  vtkNew<vtkStringArray> names;
  names->SetName("TerminationReasonNames");
  vtkNew<vtkDoubleArray> rejected;
  rejected->SetName("RejectedSeeds");
  rejected->SetNumberOfComponents(dti::kTerminationCount);
  rejected->SetNumberOfTuples(1);
  for (int r = 0; r < dti::kTerminationCount; ++r)
  {
    names->InsertNextValue(dti::TerminationName(static_cast<dti::Termination>(r)));
    rejected->SetComponent(0, r, static_cast<double>(fibers.rejected[r]));
    rejected->SetComponentName(r, dti::TerminationName(static_cast<dti::Termination>(r)));
  }
  fd->AddArray(names);
  fd->AddArray(rejected);
  if (p.integrator == dti::Integrator::RungeKutta45)
  {
    vtkNew<vtkDoubleArray> error;
    error->SetName("AdaptiveErrorEstimate");
    error->SetNumberOfComponents(2);
    error->SetComponentName(0, "Mean");
    error->SetComponentName(1, "Maximum");
    error->InsertNextTuple2(
      fibers.keptSteps > 0 ? fibers.errorSum / static_cast<double>(fibers.keptSteps) : 0.0,
      fibers.errorMax);
    fd->AddArray(error);
    scalar("RetriedSteps", static_cast<double>(fibers.retried));
  }
}

void vtkDTIFiberTracking::ReportEmpty(
  const dtivtk::FiberOutput& fibers, vtkIdType seedCount, vtkPolyData* output)
{
  if (output->GetNumberOfCells() > 0 || seedCount == 0)
    return;
  // Every seed dropped: say why, by reason, where the user looks (not only in field data).
  std::ostringstream why;
  for (int r = 0; r < dti::kTerminationCount; ++r)
  {
    if (fibers.rejected[r] > 0)
      why << ", " << fibers.rejected[r] << " "
          << dti::TerminationName(static_cast<dti::Termination>(r));
  }
  if (fibers.shortFibers > 0)
    why << ", " << fibers.shortFibers << " shorter than MinimumLength or of one point";
  vtkWarningMacro("No fiber was kept from " << seedCount << " seeds (" << why.str().substr(2)
                                            << "): check StoppingThreshold, the seeds' place, "
                                               "StepSize and MinimumLength.");
}

void vtkDTIFiberTracking::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaskArray: " << (this->MaskArray ? this->MaskArray : "(none)") << "\n";
  for (auto* region : { this->IncludeRegion, this->ExcludeRegion, this->EndRegion })
    os << indent << "Region: " << (region ? region->GetClassName() : "(none)") << "\n";
  os << indent << "SeedingMode: " << this->SeedingMode << " axis " << this->SeedSliceAxis
     << " index " << this->SeedSliceIndex << " per voxel " << this->SeedsPerVoxel
     << " random seed " << this->RandomSeed << "\n";
  os << indent << "IntegrationMethod: " << this->IntegrationMethod << " step " << this->StepSize
     << " (" << (this->StepUnit == VOXELS ? "voxels" : "mm") << ") min " << this->MinimumStepSize
     << " max " << this->MaximumStepSize << " tolerance " << this->Tolerance << "\n";
  os << indent << "Stopping: measure " << this->StoppingMeasure << " threshold "
     << this->StoppingThreshold << " angle " << this->MaximumAngle << " length "
     << this->MinimumLength << "-" << this->MaximumLength << " steps "
     << this->MaximumNumberOfSteps << " direction " << this->TrackingDirection << "\n";
  os << indent << "OutputPrecision: "
     << (this->OutputPrecision == DOUBLE_PRECISION ? "double" : "single") << "\n";
}
