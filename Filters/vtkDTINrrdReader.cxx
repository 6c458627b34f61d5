#include "vtkDTINrrdReader.h"

#include "DTINrrdGeometry.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTINrrdReaderChecks.h"
#include "vtkDTINrrdReaderConvert.h"
#include "vtkDTITensorArrays.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include <teem/nrrd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <new>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDTINrrdReader);

namespace nrrdcore = dti::nrrd;

// Teem's enums and the core's are the same lists in the same order (checked here, so that a
// Teem with other values fails to compile instead of mislabelling axes).
static_assert(static_cast<int>(nrrdcore::Space::LeftHanded3DTime) == nrrdSpace3DLeftHandedTime,
  "space enums differ");
static_assert(static_cast<int>(nrrdcore::AxisKind::MaskedMatrix3D) == nrrdKind3DMaskedMatrix,
  "kind enums differ");
static_assert(static_cast<int>(nrrdcore::AxisKind::SymMatrix3D) == nrrdKind3DSymMatrix,
  "kind enums differ");
static_assert(static_cast<int>(nrrdcore::Centering::Cell) == nrrdCenterCell, "centers differ");

namespace
{
using dtivtk::nrrdio::Addressing;
using dtivtk::nrrdio::ConvertOriented;
using dtivtk::nrrdio::CopyComponents;
using dtivtk::nrrdio::DispatchType;
using dtivtk::nrrdio::LoadNrrd;
using dtivtk::nrrdio::NonFiniteCounter;
using dtivtk::nrrdio::NrrdPtr;
using dtivtk::nrrdio::VtkTypeOf;

nrrdcore::Header HeaderOf(const Nrrd* nrrd)
{
  nrrdcore::Header header;
  header.space = nrrd->space >= 0 && nrrd->space <= nrrdcore::kLastSpace
    ? static_cast<nrrdcore::Space>(nrrd->space)
    : nrrdcore::Space::Unknown;
  header.spaceDimension = nrrd->spaceDim;
  const unsigned int sd = std::min<unsigned int>(nrrd->spaceDim, NRRD_SPACE_DIM_MAX);
  for (unsigned int a = 0; a < nrrd->dim && a < NRRD_DIM_MAX; ++a)
  {
    const NrrdAxisInfo& info = nrrd->axis[a];
    nrrdcore::Axis axis;
    axis.size = info.size;
    axis.kind = info.kind >= 0 && info.kind <= nrrdcore::kLastAxisKind
      ? static_cast<nrrdcore::AxisKind>(info.kind)
      : nrrdcore::AxisKind::Unknown;
    axis.centering = info.center == nrrdCenterNode ? nrrdcore::Centering::Node
      : info.center == nrrdCenterCell              ? nrrdcore::Centering::Cell
                                                   : nrrdcore::Centering::Unknown;
    axis.spacing = info.spacing;
    axis.min = info.min;
    axis.max = info.max;
    if (sd > 0 && !std::isnan(info.spaceDirection[0]))
    {
      axis.direction.assign(info.spaceDirection, info.spaceDirection + sd);
    }
    header.axes.push_back(axis);
  }
  if (sd > 0 && !std::isnan(nrrd->spaceOrigin[0]))
  {
    header.origin.assign(nrrd->spaceOrigin, nrrd->spaceOrigin + sd);
  }
  // Teem: measurementFrame[i][j] is column i, row j; unset entries are NaN.
  if (sd > 0 && !std::isnan(nrrd->measurementFrame[0][0]))
  {
    for (unsigned int col = 0; col < sd; ++col)
    {
      header.measurementFrame.emplace_back(
        nrrd->measurementFrame[col], nrrd->measurementFrame[col] + sd);
    }
  }
  return header;
}

std::vector<std::pair<std::string, std::string>> KeyValuesOf(const Nrrd* nrrd)
{
  std::vector<std::pair<std::string, std::string>> pairs;
  const unsigned int n = nrrdKeyValueSize(nrrd);
  for (unsigned int i = 0; i < n; ++i)
  {
    const char* key = nrrd->kvp[2 * i];
    const char* value = nrrd->kvp[2 * i + 1];
    pairs.emplace_back(key ? key : "", value ? value : "");
  }
  return pairs;
}

// Everything decided before the data are read, shared by RequestInformation and RequestData.
struct Plan
{
  nrrdcore::Interpretation geometry;
  nrrdcore::DwiTable dwi;
  bool isDwi = false;
  int sampleType = nrrdTypeUnknown;
  std::vector<std::pair<std::string, std::string>> keyValues;
  std::vector<std::string> spaceUnits;
  std::string sampleUnits;
};

// Builds the plan from a loaded header; on failure `error` says why.
bool MakePlan(const Nrrd* nrrd, const nrrdcore::Options& options, Plan& plan, std::string& error)
{
  plan = Plan();
  if (nrrd->type <= nrrdTypeUnknown || nrrd->type >= nrrdTypeBlock)
  {
    error = "the sample type is 'block' or unknown, expected a numeric type";
    return false;
  }
  plan.sampleType = nrrd->type;
  if (!nrrdcore::Interpret(HeaderOf(nrrd), options, plan.geometry, error))
  {
    return false;
  }
  plan.keyValues = KeyValuesOf(nrrd);
  for (unsigned int i = 0; i < nrrd->spaceDim && i < NRRD_SPACE_DIM_MAX; ++i)
  {
    plan.spaceUnits.emplace_back(nrrd->spaceUnits[i] ? nrrd->spaceUnits[i] : "");
  }
  if (std::all_of(plan.spaceUnits.begin(), plan.spaceUnits.end(),
        [](const std::string& u) { return u.empty(); }))
  {
    plan.spaceUnits.clear();
  }
  plan.sampleUnits = nrrd->sampleUnits ? nrrd->sampleUnits : "";
  const nrrdcore::Content content = plan.geometry.content;
  if (content == nrrdcore::Content::Components || content == nrrdcore::Content::Scalar)
  {
    const nrrdcore::DwiStatus status =
      nrrdcore::ParseDwi(plan.keyValues, plan.geometry.components, plan.dwi, error);
    if (status == nrrdcore::DwiStatus::Error)
    {
      return false;
    }
    plan.isDwi = status == nrrdcore::DwiStatus::Ok;
  }
  return true;
}

vtkSmartPointer<vtkDoubleArray> Matrix3Array(const char* name, const Eigen::Matrix3d& m)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(9);
  array->SetNumberOfTuples(1);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      array->SetComponent(0, 3 * r + c, m(r, c));
  return array;
}

void AddString(vtkFieldData* fd, const char* name, const std::vector<std::string>& values)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  for (const std::string& v : values)
    array->InsertNextValue(v);
  fd->AddArray(array);
}

const char* CenteringName(const Nrrd* nrrd, int axis)
{
  if (axis < 0)
    return "none";
  switch (nrrd->axis[axis].center)
  {
    case nrrdCenterCell:
      return "cell";
    case nrrdCenterNode:
      return "node";
    default:
      return "unknown";
  }
}
} // namespace

vtkDTINrrdReader::vtkDTINrrdReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkDTINrrdReader::~vtkDTINrrdReader()
{
  this->SetFileName(nullptr);
}

int vtkDTINrrdReader::CanReadFile(const char* name)
{
  if (!name)
  {
    return 0;
  }
  std::ifstream file(name, std::ios::binary);
  char magic[7] = { 0 };
  if (!file.read(magic, sizeof(magic)))
  {
    return 0;
  }
  return std::memcmp(magic, "NRRD000", sizeof(magic)) == 0 ? 1 : 0;
}

namespace
{
nrrdcore::Options OptionsOf(int outputSpace, bool applyFrame)
{
  nrrdcore::Options options;
  options.outputInRAS = outputSpace == vtkDTINrrdReader::RAS;
  options.applyMeasurementFrame = applyFrame;
  return options;
}
}

int vtkDTINrrdReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // A file that cannot be used gives one error here and an empty image: the request still
  // succeeds (an empty whole extent), so that the pipeline adds no errors of its own and
  // RequestData has nothing to repeat.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int empty[6] = { 0, -1, 0, -1, 0, -1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
  this->HeaderUsable = false;
  this->SetErrorCode(vtkErrorCode::NoError);
  if (this->OutputSpace != RAS && this->OutputSpace != FILE_SPACE)
  {
    vtkErrorMacro("OutputSpace is " << this->OutputSpace
                                    << ": expected 0 (RAS) or 1 (File Space).");
    return 1;
  }
  if (this->NonFiniteSamples != REJECT_FILE && this->NonFiniteSamples != REPLACE_WITH_ZERO)
  {
    vtkErrorMacro("NonFiniteSamples is " << this->NonFiniteSamples
                                         << ": expected 0 (Reject File) or 1 (Replace With Zero).");
    return 1;
  }
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No file name: set FileName to a .nrrd or .nhdr file.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return 1;
  }
  NrrdPtr header;
  std::string error;
  if (!dtivtk::nrrdio::CheckReadableFile(this->FileName, error))
  {
    vtkErrorMacro("Cannot read the NRRD file '" << this->FileName << "': " << error
                                                << " (a .nrrd or .nhdr file).");
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    return 1;
  }
  if (!LoadNrrd(this->FileName, true, header.nrrd, error))
  {
    vtkErrorMacro("Cannot read the NRRD file '" << this->FileName << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return 1;
  }
  // The measurement frame changes values, not the geometry: it is checked in RequestData, so
  // that a reader created with its FileName first (paraview.simple, the GUI's File > Open)
  // says nothing about a frame that ApplyMeasurementFrame, set just after, will not use.
  Plan plan;
  if (!MakePlan(header.nrrd, OptionsOf(this->OutputSpace, false), plan, error))
  {
    vtkErrorMacro("Cannot use the NRRD file '" << this->FileName << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return 1;
  }
  const nrrdcore::Interpretation& g = plan.geometry;
  int extent[6] = { 0, static_cast<int>(g.dimensions[0]) - 1, 0,
    static_cast<int>(g.dimensions[1]) - 1, 0, static_cast<int>(g.dimensions[2]) - 1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::SPACING(), g.spacing.data(), 3);
  outInfo->Set(vtkDataObject::ORIGIN(), g.origin.data(), 3);
  double direction[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      direction[3 * r + c] = g.direction(r, c);
  outInfo->Set(vtkDataObject::DIRECTION(), direction, 9);
  this->HeaderUsable = true;
  return 1;
}

namespace
{
// What was applied, for the user and for later filters.
void AddFieldData(vtkFieldData* fd, const Plan& plan, const Nrrd* nrrd)
{
  const nrrdcore::Interpretation& g = plan.geometry;
  AddString(fd, "FileSpace", { nrrdcore::SpaceName(g.fileSpace) });
  AddString(fd, "OutputSpace", { nrrdcore::SpaceName(g.outputSpace) });
  AddString(fd, "FileKind",
    { g.componentAxis >= 0
        ? nrrdcore::KindName(static_cast<nrrdcore::AxisKind>(nrrd->axis[g.componentAxis].kind))
        : "scalar" });
  AddString(fd, "Centerings",
    { CenteringName(nrrd, g.spatialAxes[0]), CenteringName(nrrd, g.spatialAxes[1]),
      CenteringName(nrrd, g.spatialAxes[2]) });
  if (g.hasMeasurementFrame)
  {
    fd->AddArray(Matrix3Array("MeasurementFrame", g.measurementFrame));
  }
  vtkNew<vtkIntArray> applied;
  applied->SetName("MeasurementFrameApplied");
  applied->InsertNextValue(g.measurementFrameApplied ? 1 : 0);
  fd->AddArray(applied);
  if (nrrdcore::IsTensor(g.content) || g.content == nrrdcore::Content::Vector3 || plan.isDwi)
  {
    fd->AddArray(Matrix3Array("ValueRotation", g.valueRotation));
  }
  if (!plan.spaceUnits.empty())
  {
    AddString(fd, "SpaceUnits", plan.spaceUnits);
  }
  if (!plan.sampleUnits.empty())
  {
    AddString(fd, "SampleUnits", { plan.sampleUnits });
  }
  if (!plan.keyValues.empty())
  {
    std::vector<std::string> pairs;
    for (const auto& kv : plan.keyValues)
      pairs.push_back(kv.first + ":=" + kv.second);
    AddString(fd, "NrrdKeyValues", pairs);
  }
  if (plan.isDwi)
  {
    vtkNew<vtkDoubleArray> b, bValues, gradients;
    b->SetName("DWIBValue");
    b->InsertNextValue(plan.dwi.bValue);
    bValues->SetName("DWIBValues");
    gradients->SetName("DWIGradients");
    gradients->SetNumberOfComponents(3);
    for (std::size_t i = 0; i < plan.dwi.gradients.size(); ++i)
    {
      // Gradients are given in the measurement frame, like tensors: R g in the output space.
      const Eigen::Vector3d gOut = g.valueRotation * plan.dwi.gradients[i];
      gradients->InsertNextTuple3(gOut[0], gOut[1], gOut[2]);
      bValues->InsertNextValue(plan.dwi.bValues[i]);
    }
    fd->AddArray(b);
    fd->AddArray(bValues);
    fd->AddArray(gradients);
  }
}

// Moves the samples of `nrrd` into point arrays of `image` (rotated tensors or vectors and
// their mask, or every component in the file's type). Returns false when the user aborted;
// throws std::bad_alloc when an array cannot be allocated.
bool ReadValues(const Plan& plan, const Nrrd* nrrd, const Addressing& at, bool replace,
  unsigned char* flagPtr, NonFiniteCounter& bad, vtkAlgorithm* algorithm, vtkImageData* image)
{
  const nrrdcore::Interpretation& g = plan.geometry;
  const nrrdcore::Content content = g.content;
  const vtkIdType points = static_cast<vtkIdType>(at.Points());
  bool completed = true;
  if (nrrdcore::IsTensor(content) || content == nrrdcore::Content::Vector3)
  {
    const bool tensor = nrrdcore::IsTensor(content);
    const bool masked = nrrdcore::IsMasked(content);
    // Rotated values in float, or in double for double files.
    auto convert = [&](auto values, auto mask) {
      values->SetName(tensor ? dtivtk::kTensors : "Vectors");
      values->SetNumberOfComponents(tensor ? 9 : 3);
      dtivtk::nrrdio::AllocateTuples(values.GetPointer(), points);
      if (masked)
      {
        mask->SetName("Mask");
        dtivtk::nrrdio::AllocateTuples(mask.GetPointer(), points);
      }
      DispatchType(plan.sampleType, nrrd->data, [&](auto* data) {
        completed = ConvertOriented(data, at, content, g.valueRotation, values->GetPointer(0),
          masked ? mask->GetPointer(0) : nullptr, flagPtr, bad, algorithm);
      });
      if (tensor)
        image->GetPointData()->SetTensors(values);
      else
        image->GetPointData()->SetVectors(values);
      if (masked)
        image->GetPointData()->AddArray(mask);
    };
    if (plan.sampleType == nrrdTypeDouble)
      convert(vtkSmartPointer<vtkDoubleArray>::New(), vtkSmartPointer<vtkDoubleArray>::New());
    else
      convert(vtkSmartPointer<vtkFloatArray>::New(), vtkSmartPointer<vtkFloatArray>::New());
    return completed;
  }
  vtkSmartPointer<vtkDataArray> values;
  DispatchType(plan.sampleType, nrrd->data,
    [&](auto* data) { values = CopyComponents(data, at, replace, flagPtr, bad, algorithm); });
  if (values)
  {
    values->SetName(plan.isDwi ? "DWI" : "ImageScalars");
    image->GetPointData()->SetScalars(values);
  }
  return values != nullptr;
}
} // namespace

bool vtkDTINrrdReader::FitsMemory(bool flags)
{
  // The header again (cheap): the budget is checked before Teem allocates the samples.
  NrrdPtr header;
  std::string error;
  Plan plan;
  if (!LoadNrrd(this->FileName, true, header.nrrd, error) ||
    !MakePlan(header.nrrd, OptionsOf(this->OutputSpace, this->ApplyMeasurementFrame != 0), plan,
      error))
  {
    return true; // reading the data will say what is wrong
  }
  const nrrdcore::Interpretation& g = plan.geometry;
  const std::string what = "reading the " + std::to_string(g.dimensions[0]) + " x " +
    std::to_string(g.dimensions[1]) + " x " + std::to_string(g.dimensions[2]) + " x " +
    std::to_string(g.components) + " samples (file and output arrays)";
  if (!dtivtk::FitsMemoryBudget(dtivtk::nrrdio::ReadBytes(header.nrrd, g, flags), what, error))
  {
    vtkErrorMacro("Cannot read the NRRD file '" << this->FileName << "': " << error
                                                << ". Expected a file that fits in memory.");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return false;
  }
  return true;
}

int vtkDTINrrdReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  if (!output)
  {
    vtkErrorMacro("Expected a vtkImageData output.");
    return 0;
  }
  output->Initialize();
  // The pipeline asks again while the (empty) output lacks the whole extent: say it once.
  if (!this->HeaderUsable || this->DataFailedAt == this->GetMTime())
  {
    return 1; // RequestInformation or an earlier RequestData said why
  }
  this->UpdateProgress(0.0);
  const bool replace = this->NonFiniteSamples == REPLACE_WITH_ZERO;
  if (!this->FitsMemory(replace))
  {
    this->DataFailedAt = this->GetMTime();
    return 1;
  }

  NrrdPtr file;
  std::string error;
  if (!LoadNrrd(this->FileName, false, file.nrrd, error))
  {
    vtkErrorMacro("Cannot read the data of the NRRD file '" << this->FileName << "': " << error
                                                            << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  // The file is interpreted again: it may have changed since RequestInformation.
  Plan plan;
  if (!MakePlan(file.nrrd, OptionsOf(this->OutputSpace, this->ApplyMeasurementFrame != 0),
        plan, error))
  {
    vtkErrorMacro("Cannot use the NRRD file '" << this->FileName << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  this->UpdateProgress(0.2);
  const nrrdcore::Interpretation& g = plan.geometry;
  const Addressing at(file.nrrd, g);
  const vtkIdType points = static_cast<vtkIdType>(at.Points());
  const bool floating = plan.sampleType == nrrdTypeFloat || plan.sampleType == nrrdTypeDouble;

  vtkNew<vtkImageData> image;
  image->SetExtent(0, static_cast<int>(g.dimensions[0]) - 1, 0,
    static_cast<int>(g.dimensions[1]) - 1, 0, static_cast<int>(g.dimensions[2]) - 1);
  image->SetOrigin(g.origin.data());
  image->SetSpacing(g.spacing.data());
  double direction[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      direction[3 * r + c] = g.direction(r, c);
  image->SetDirectionMatrix(direction);

  NonFiniteCounter bad;
  bool completed = true;
  vtkSmartPointer<vtkUnsignedCharArray> flags;
  try
  {
    // The flag array exists only when it can be needed (floating samples, replace mode).
    if (replace && floating)
    {
      flags = vtkSmartPointer<vtkUnsignedCharArray>::New();
      flags->SetName("NonFiniteSample");
      dtivtk::nrrdio::AllocateTuples(flags.GetPointer(), points);
    }
    completed = ReadValues(
      plan, file.nrrd, at, replace, flags ? flags->GetPointer(0) : nullptr, bad, this, image);
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Not enough memory for the " << points << " voxels x " << g.components
                                               << " components of '" << this->FileName
                                               << "': expected a file that fits in memory.");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  if (!completed)
  {
    return 1; // aborted by the user: an empty output, no error
  }
  const vtkIdType nonFinite = bad.Total();
  if (nonFinite > 0 && !replace)
  {
    vtkErrorMacro("The NRRD file '"
      << this->FileName << "' has NaN or Inf samples (or values beyond the float range once "
      << "rotated) in " << nonFinite << " of " << points
      << " voxels, expected finite values (set NonFiniteSamples to replace them with 0 "
         "instead).");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  if (nonFinite > 0)
  {
    vtkWarningMacro(<< nonFinite << " of " << points << " voxels of '" << this->FileName
                    << "' have NaN or Inf samples: they are set to 0 and marked in the point "
                       "array NonFiniteSample.");
  }
  if (flags)
  {
    image->GetPointData()->AddArray(flags);
  }
  AddFieldData(image->GetFieldData(), plan, file.nrrd);
  output->ShallowCopy(image);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkDTINrrdReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "OutputSpace: " << (this->OutputSpace == RAS ? "RAS" : "file space") << "\n";
  os << indent << "ApplyMeasurementFrame: " << this->ApplyMeasurementFrame << "\n";
  os << indent << "NonFiniteSamples: "
     << (this->NonFiniteSamples == REJECT_FILE ? "reject file" : "replace with zero") << "\n";
}
