#include "vtkDTINiftiReader.h"

#include "DTINifti.h"
#include "DTINiftiTensors.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTINrrdReaderConvert.h" // ForBlocks, NonFiniteCounter, AllocateTuples
#include "vtkDTITensorArrays.h"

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

#include <Eigen/Dense>

#include <cmath>
#include <memory>
#include <new>
#include <sstream>
#include <type_traits>

vtkStandardNewMacro(vtkDTINiftiReader);

namespace nii = dti::nifti;

// Everything decided from the header, before the values are read.
struct vtkDTINiftiReaderPlan
{
  nii::Header header;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  nii::MatrixSource source = nii::MatrixSource::PixDim;
  std::string matrixWarning;
  nii::LayoutChoice choice;
  nii::EigenSetPaths eigen;
  Eigen::Matrix3d valueRotation = Eigen::Matrix3d::Identity(); ///< D_out = Q D Q^T
  double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 }, direction[9] = { 0 };
  int dims[3] = { 1, 1, 1 };
  std::uint64_t voxels = 0, perVoxel = 0;
  bool compressed = false;

  bool IsTensor() const { return this->choice.layout != nii::Layout::NotTensor; }
};

namespace
{
using dtivtk::nrrdio::ForBlocks;
using dtivtk::nrrdio::NonFiniteCounter;
using Plan = vtkDTINiftiReaderPlan;

// Q of D_out = Q D Q^T: the frame's rotation into world, then into the voxel axes for
// VOXEL_SPACE output.
void SetValueRotation(Plan& plan, bool ras)
{
  const Eigen::Matrix3d a = plan.matrix.topLeftCorner<3, 3>();
  plan.valueRotation = nii::FrameToWorld(plan.choice.frame, a);
  if (!ras)
  {
    plan.valueRotation = nii::PolarRotation(a).transpose() * plan.valueRotation;
  }
}

bool MakePlan(
  const std::string& path, int layout, int frame, bool ras, Plan& plan, std::string& error)
{
  plan = Plan();
  nii::Image image;
  if (!image.OpenHeader(path, error) ||
    !nii::VoxelToWorld(image.GetHeader(), plan.matrix, plan.source, plan.matrixWarning, error) ||
    !nii::ChooseLayout(image.GetHeader(), path, static_cast<nii::Layout>(layout),
      static_cast<nii::Frame>(frame), plan.choice, error))
  {
    return false;
  }
  plan.header = image.GetHeader();
  plan.compressed = image.IsCompressed();
  plan.voxels = image.Voxels();
  plan.perVoxel = image.ValuesPerVoxel();
  if (plan.choice.layout == nii::Layout::EigenSet && !nii::FindEigenSet(path, plan.eigen, error))
  {
    return false;
  }
  const Eigen::Matrix3d a = plan.matrix.topLeftCorner<3, 3>();
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
  {
    plan.dims[i] = static_cast<int>(plan.header.dim[i + 1]);
    plan.spacing[i] = a.col(i).norm();
    if (ras)
    {
      plan.origin[i] = plan.matrix(i, 3);
      direction.col(i) = a.col(i) / plan.spacing[i];
    }
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      plan.direction[3 * r + c] = direction(r, c);
  SetValueRotation(plan, ras);
  return true;
}

// One line for the panel (whose field shows its end when it is long): what was chosen, and
// for a guess how to change it. The full reason goes into the warning and the field data.
std::string Describe(const Plan& plan)
{
  std::ostringstream text;
  text << (plan.choice.assumed ? "Guess: " : "") << nii::InfoOf(plan.choice.layout).name;
  if (plan.IsTensor())
    text << ", frame " << nii::FrameName(plan.choice.frame);
  text << ", " << nii::MatrixSourceName(plan.source) << " matrix"
       << (plan.choice.assumed ? "; set Tensor Layout if wrong." : ".");
  return text.str();
}

// The sibling files of a dtifit set, each checked against the _V1 file's grid and matrix.
bool OpenEigenSet(const Plan& plan, double budget, std::unique_ptr<nii::Image> (&v)[3],
  std::unique_ptr<nii::Image> (&l)[3], std::string& error)
{
  for (int k = 0; k < 6; ++k)
  {
    const std::string& path = k < 3 ? plan.eigen.v[k] : plan.eigen.l[k - 3];
    std::unique_ptr<nii::Image>& image = k < 3 ? v[k] : l[k - 3];
    if (path.empty())
      continue;
    image = std::make_unique<nii::Image>();
    Eigen::Matrix4d m;
    nii::MatrixSource source;
    std::string warning;
    if (!image->ReadValues(path, budget, error) ||
      !nii::VoxelToWorld(image->GetHeader(), m, source, warning, error))
    {
      error = "'" + path + "': " + error;
      return false;
    }
    const std::uint64_t want = k < 3 ? 3 : 1;
    const double scale = plan.matrix.topLeftCorner<3, 3>().norm();
    if (image->Voxels() != plan.voxels || image->ValuesPerVoxel() != want ||
      image->GetHeader().dim[1] != plan.dims[0] || image->GetHeader().dim[2] != plan.dims[1] ||
      (m - plan.matrix).cwiseAbs().maxCoeff() > 1e-4 * (1 + scale))
    {
      error = "'" + path + "' does not match the _V1 file: expected the same grid and " +
        "voxel-to-world matrix with " + std::to_string(want) + " value(s) a voxel";
      return false;
    }
  }
  return true;
}

// Converts the tensors into `values` (9 a voxel) and `mask`; false when aborted.
template<class T>
bool ConvertTensors(const Plan& plan, const nii::Image& file, const nii::Image* v[3],
  const nii::Image* l[3], T* values, T* mask, unsigned char* flags, NonFiniteCounter& bad,
  vtkAlgorithm* algorithm)
{
  const Eigen::Matrix3d& q = plan.valueRotation;
  const bool eigen = plan.choice.layout == nii::Layout::EigenSet;
  return ForBlocks(algorithm, plan.voxels,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& badHere = bad.counts.Local();
      for (vtkIdType p = begin; p < end; ++p)
      {
        const std::uint64_t voxel = static_cast<std::uint64_t>(p);
        const dti::Tensor d = eigen ? nii::EigenSetTensor(v, l, voxel)
                                    : nii::FileTensor(file, plan.choice.layout, voxel);
        const dti::Tensor out = q * d * q.transpose();
        T* o = values + 9 * p;
        bool finite = d.allFinite();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
          {
            o[3 * r + c] = static_cast<T>(out(r, c));
            finite = finite && std::isfinite(o[3 * r + c]);
          }
        if (!finite)
        {
          ++badHere;
          std::fill(o, o + 9, T(0));
        }
        if (flags)
          flags[p] = finite ? 0 : 1;
        mask[p] = finite && !(d.array() == 0).all() ? T(1) : T(0);
      }
    });
}

// Copies every volume of the file as a component of `values` (file type T, or the scaled
// values in T); non-finite voxels counted, and zeroed and flagged when `flags`.
template<class T, class Stored>
bool CopyScalars(const Plan& plan, const nii::Image& file, bool scaled, T* values,
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  const std::uint64_t n = plan.perVoxel;
  return ForBlocks(algorithm, plan.voxels,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkIdType& badHere = bad.counts.Local();
      for (vtkIdType p = begin; p < end; ++p)
      {
        T* o = values + n * static_cast<std::uint64_t>(p);
        bool finite = true;
        for (std::uint64_t c = 0; c < n; ++c)
        {
          o[c] = scaled ? static_cast<T>(file.Value(static_cast<std::uint64_t>(p), c))
                        : static_cast<T>(file.RawAs<Stored>(static_cast<std::uint64_t>(p), c));
          finite = finite && std::isfinite(static_cast<double>(o[c]));
        }
        if (!finite)
        {
          ++badHere;
          if (flags)
            std::fill(o, o + n, T(0));
        }
        if (flags)
          flags[p] = finite ? 0 : 1;
      }
    });
}

template<class Work>
void DispatchStored(int datatype, Work&& work)
{
  switch (datatype)
  {
    case nii::UInt8:
      work(static_cast<unsigned char*>(nullptr));
      break;
    case nii::Int8:
      work(static_cast<signed char*>(nullptr));
      break;
    case nii::Int16:
      work(static_cast<std::int16_t*>(nullptr));
      break;
    case nii::UInt16:
      work(static_cast<std::uint16_t*>(nullptr));
      break;
    case nii::Int32:
      work(static_cast<std::int32_t*>(nullptr));
      break;
    case nii::UInt32:
      work(static_cast<std::uint32_t*>(nullptr));
      break;
    case nii::Int64:
      work(static_cast<long long*>(nullptr));
      break;
    case nii::UInt64:
      work(static_cast<unsigned long long*>(nullptr));
      break;
    case nii::Float32:
      work(static_cast<float*>(nullptr));
      break;
    default:
      work(static_cast<double*>(nullptr));
      break;
  }
}

bool WideType(int datatype)
{
  return nii::BytesPerValue(datatype) >= 4 && datatype != nii::Float32;
}

// The scalars in the file's type (vtkAOSDataArrayTemplate<Stored>) or, when scaled, in float
// (double for 32/64-bit integer and float64 files).
vtkSmartPointer<vtkDataArray> ReadScalars(const Plan& plan, const nii::Image& file,
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm, bool& completed)
{
  vtkSmartPointer<vtkDataArray> result;
  const bool scaled = file.HasScaling();
  DispatchStored(plan.header.datatype,
    [&](auto* tag)
    {
      using Stored = std::remove_pointer_t<decltype(tag)>;
      auto fill = [&](auto array)
      {
        using T = typename std::remove_pointer_t<decltype(array.GetPointer())>::ValueType;
        array->SetNumberOfComponents(static_cast<int>(plan.perVoxel));
        dtivtk::AllocateTuples(array.GetPointer(), static_cast<vtkIdType>(plan.voxels));
        completed =
          CopyScalars<T, Stored>(plan, file, scaled, array->GetPointer(0), flags, bad, algorithm);
        result = array;
      };
      if (!scaled)
        fill(vtkSmartPointer<vtkAOSDataArrayTemplate<Stored>>::New());
      else if (WideType(plan.header.datatype))
        fill(vtkSmartPointer<vtkAOSDataArrayTemplate<double>>::New());
      else
        fill(vtkSmartPointer<vtkAOSDataArrayTemplate<float>>::New());
    });
  result->SetName("ImageScalars");
  return result;
}

void AddString(vtkFieldData* fd, const char* name, const std::string& value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

void AddDoubles(vtkFieldData* fd, const char* name, const double* values, int n)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(n);
  array->InsertNextTuple(values);
  fd->AddArray(array);
}

void AddFieldData(vtkFieldData* fd, const Plan& plan, bool ras)
{
  AddString(fd, "OutputSpace", ras ? "RAS" : "Voxel");
  AddString(fd, "MatrixSource", nii::MatrixSourceName(plan.source));
  double m[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m[4 * r + c] = plan.matrix(r, c);
  AddDoubles(fd, "VoxelToWorld", m, 16);
  AddString(fd, "TensorLayout", nii::InfoOf(plan.choice.layout).name);
  AddString(fd, "LayoutInformation", Describe(plan));
  AddString(fd, "LayoutReason", plan.choice.reason);
  if (plan.IsTensor())
  {
    AddString(fd, "TensorFrame", nii::FrameName(plan.choice.frame));
    double q[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        q[3 * r + c] = plan.valueRotation(r, c);
    AddDoubles(fd, "ValueRotation", q, 9);
  }
  vtkNew<vtkIntArray> intent;
  intent->SetName("NiftiIntentCode");
  intent->InsertNextValue(plan.header.intentCode);
  fd->AddArray(intent);
  if (!plan.header.description.empty())
    AddString(fd, "NiftiDescription", plan.header.description);
}
} // namespace

vtkDTINiftiReader::vtkDTINiftiReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkDTINiftiReader::~vtkDTINiftiReader()
{
  this->SetFileName(nullptr);
}

int vtkDTINiftiReader::CanReadFile(const char* name)
{
  nii::Image image;
  std::string error;
  return name && image.OpenHeader(name, error) ? 1 : 0;
}

bool vtkDTINiftiReader::CheckRequest()
{
  // Enumerations out of range are said, not clamped (as the other proxies' are).
  const std::string file = this->FileName && *this->FileName
    ? std::string("Cannot read the NIfTI file '") + this->FileName + "': "
    : std::string();
  std::string wrong;
  if (this->OutputSpace != RAS && this->OutputSpace != VOXEL_SPACE)
    wrong = "OutputSpace is " + std::to_string(this->OutputSpace) +
      ", expected 0 (RAS) or 1 (Voxel Space)";
  else if (this->NonFiniteSamples != REJECT_FILE && this->NonFiniteSamples != REPLACE_WITH_ZERO)
    wrong = "NonFiniteSamples is " + std::to_string(this->NonFiniteSamples) +
      ", expected 0 (Reject File) or 1 (Replace With Zero)";
  else if (this->TensorLayout < 0 || this->TensorLayout > static_cast<int>(nii::Layout::NotTensor))
    wrong = "TensorLayout is " + std::to_string(this->TensorLayout) +
      ", expected 0 (Auto) to 6 (Not A Tensor)";
  else if (this->TensorFrame < 0 || this->TensorFrame > static_cast<int>(nii::Frame::FslVoxel))
    wrong = "TensorFrame is " + std::to_string(this->TensorFrame) +
      ", expected 0 (Auto), 1 (World) or 2 (FSL Voxel)";
  if (!wrong.empty())
  {
    vtkErrorMacro(<< file << wrong << ".");
    return false;
  }
  if (file.empty())
  {
    vtkErrorMacro("No file name: set FileName to a .nii or .nii.gz file.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return false;
  }
  return true;
}

int vtkDTINiftiReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // A file that cannot be used gives one error here and an empty image; the request succeeds.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int empty[6] = { 0, -1, 0, -1, 0, -1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
  this->HeaderUsable = false;
  this->LayoutInformation.clear();
  this->SetErrorCode(vtkErrorCode::NoError);
  if (!this->CheckRequest())
  {
    return 1;
  }
  Plan plan;
  std::string error;
  if (!MakePlan(this->FileName, this->TensorLayout, this->TensorFrame, this->OutputSpace == RAS,
        plan, error))
  {
    vtkErrorMacro("Cannot read the NIfTI file '" << this->FileName << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    this->LayoutInformation = "Cannot read the file: " + error;
    return 1;
  }
  // A guess that RequestData checked against the values stays until a property changes.
  this->LayoutInformation =
    this->CheckedAt == this->GetMTime() ? this->CheckedInformation : Describe(plan);
  const int extent[6] = { 0, plan.dims[0] - 1, 0, plan.dims[1] - 1, 0, plan.dims[2] - 1 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::SPACING(), plan.spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), plan.origin, 3);
  outInfo->Set(vtkDataObject::DIRECTION(), plan.direction, 9);
  this->HeaderUsable = true;
  return 1;
}

namespace
{
// The values a read holds at its peak: the output arrays, the NonFiniteSample flags, and for
// .nii.gz the decompressed values (a .nii is mapped: its pages belong to the page cache). A
// dtifit set: the _V1 file is what the plan measured, with its five siblings 4 times as many
// values (3 + 3 + 3 + 1 + 1 + 1 against 3).
double PeakBytes(const Plan& plan, bool replace)
{
  const int fileBytes = nii::BytesPerValue(plan.header.datatype);
  const double voxels = static_cast<double>(plan.voxels);
  const double values = voxels * static_cast<double>(plan.perVoxel) * fileBytes *
    (plan.choice.layout == nii::Layout::EigenSet ? 4 : 1);
  const bool wide =
    plan.header.datatype == nii::Float64 || (!plan.IsTensor() && WideType(plan.header.datatype));
  const double output = plan.IsTensor()
    ? voxels * 10.0 * (plan.header.datatype == nii::Float64 ? 8 : 4)
    : voxels * static_cast<double>(plan.perVoxel) * std::max(wide ? 8 : 4, fileBytes);
  return output + (replace ? voxels : 0) + (plan.compressed ? values : 0);
}

// The tensors ("Tensors", "Mask") or the scalars of the files into `image`; false when the user
// aborted; throws std::bad_alloc when an array cannot be allocated.
bool FillArrays(const Plan& plan, const nii::Image& file, const std::unique_ptr<nii::Image> (&v)[3],
  const std::unique_ptr<nii::Image> (&l)[3], unsigned char* flags, NonFiniteCounter& bad,
  vtkAlgorithm* algorithm, vtkImageData* image)
{
  const vtkIdType points = static_cast<vtkIdType>(plan.voxels);
  bool completed = true;
  if (!plan.IsTensor())
  {
    image->GetPointData()->SetScalars(ReadScalars(plan, file, flags, bad, algorithm, completed));
    return completed;
  }
  const nii::Image* vectors[3] = { v[0].get(), v[1].get(), v[2].get() };
  const nii::Image* values[3] = { l[0].get(), l[1].get(), l[2].get() };
  auto convert = [&](auto tensors, auto mask)
  {
    tensors->SetName(dtivtk::kTensors);
    tensors->SetNumberOfComponents(9);
    dtivtk::AllocateTuples(tensors.GetPointer(), points);
    mask->SetName("Mask");
    dtivtk::AllocateTuples(mask.GetPointer(), points);
    completed = ConvertTensors(plan, file, vectors, values, tensors->GetPointer(0),
      mask->GetPointer(0), flags, bad, algorithm);
    image->GetPointData()->SetTensors(tensors);
    image->GetPointData()->AddArray(mask);
  };
  if (plan.header.datatype == nii::Float64)
    convert(vtkSmartPointer<vtkDoubleArray>::New(), vtkSmartPointer<vtkDoubleArray>::New());
  else
    convert(vtkSmartPointer<vtkFloatArray>::New(), vtkSmartPointer<vtkFloatArray>::New());
  return completed;
}
} // namespace

bool vtkDTINiftiReader::ReadFiles(const Plan& plan, nii::Image& file,
  std::unique_ptr<nii::Image> (&v)[3], std::unique_ptr<nii::Image> (&l)[3])
{
  const std::string name = this->FileName;
  std::string error;
  std::ostringstream what;
  what << "reading " << plan.dims[0] << " x " << plan.dims[1] << " x " << plan.dims[2] << " x "
       << plan.perVoxel << " values (decompressed file and output arrays)";
  if (!dtivtk::FitsMemoryBudget(
        PeakBytes(plan, this->NonFiniteSamples == REPLACE_WITH_ZERO), what.str(), error))
  {
    vtkErrorMacro("Cannot read the NIfTI file '" << name << "': " << error
                                                 << ". Expected a file that fits in memory.");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return false;
  }
  const double budget = static_cast<double>(dtivtk::MemoryBudget());
  const bool eigen = plan.choice.layout == nii::Layout::EigenSet;
  if (eigen ? !OpenEigenSet(plan, budget, v, l, error) : !file.ReadValues(name, budget, error))
  {
    vtkErrorMacro("Cannot read " << (eigen ? "the dtifit set of '" : "the NIfTI file '") << name
                                 << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
  }
  return true;
}

void vtkDTINiftiReader::CheckGuess(Plan& plan, const nii::Image& file)
{
  if (plan.choice.assumed && this->TensorLayout == 0)
  {
    // The header's guess checked against the values (DTINiftiTensors.h); the panel's line too.
    nii::CheckGuessAgainstValues(file, static_cast<nii::Frame>(this->TensorFrame), plan.choice);
    SetValueRotation(plan, this->OutputSpace == RAS);
    this->LayoutInformation = Describe(plan);
    this->CheckedInformation = this->LayoutInformation;
    this->CheckedAt = this->GetMTime();
    vtkWarningMacro("'" << this->FileName << "': " << plan.choice.reason);
  }
  if (!plan.matrixWarning.empty())
  {
    vtkWarningMacro("'" << this->FileName << "': " << plan.matrixWarning << ".");
  }
}

int vtkDTINiftiReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector->GetInformationObject(0));
  if (!output)
  {
    vtkErrorMacro("Expected a vtkImageData output.");
    return 0;
  }
  output->Initialize();
  if (!this->HeaderUsable || this->DataFailedAt == this->GetMTime())
  {
    return 1; // RequestInformation or an earlier RequestData said why
  }
  this->UpdateProgress(0.0);
  const std::string name = this->FileName;
  const bool ras = this->OutputSpace == RAS;
  const bool replace = this->NonFiniteSamples == REPLACE_WITH_ZERO;
  Plan plan; // the file is interpreted again: it may have changed since RequestInformation
  std::string error;
  nii::Image file;
  std::unique_ptr<nii::Image> v[3], l[3];
  if (!MakePlan(name, this->TensorLayout, this->TensorFrame, ras, plan, error))
  {
    vtkErrorMacro("Cannot read the NIfTI file '" << name << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  if (!this->ReadFiles(plan, file, v, l))
  {
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  this->UpdateProgress(0.2);
  this->CheckGuess(plan, file);

  vtkNew<vtkImageData> image;
  image->SetExtent(0, plan.dims[0] - 1, 0, plan.dims[1] - 1, 0, plan.dims[2] - 1);
  image->SetOrigin(plan.origin);
  image->SetSpacing(plan.spacing);
  image->SetDirectionMatrix(plan.direction);
  NonFiniteCounter bad;
  bool completed = true;
  vtkNew<vtkUnsignedCharArray> flags;
  try
  {
    flags->SetName("NonFiniteSample");
    if (replace)
      dtivtk::AllocateTuples(flags, static_cast<vtkIdType>(plan.voxels));
    completed =
      FillArrays(plan, file, v, l, replace ? flags->GetPointer(0) : nullptr, bad, this, image);
  }
  catch (const std::bad_alloc&)
  {
    error = "Not enough memory for the " + std::to_string(plan.voxels) + " voxels of '" + name +
      "': expected a file that fits in memory.";
  }
  const vtkIdType nonFinite = error.empty() && completed ? bad.Total() : 0;
  if (nonFinite > 0 && !replace)
  {
    error = "The NIfTI file '" + name + "' has NaN or Inf values (or tensors beyond the float " +
      "range once rotated) in " + std::to_string(nonFinite) + " of " + std::to_string(plan.voxels) +
      " voxels, expected finite values (set NonFiniteSamples to replace them with 0 instead).";
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< error);
    this->SetErrorCode(
      nonFinite > 0 ? vtkErrorCode::FileFormatError : vtkErrorCode::OutOfDiskSpaceError);
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  if (!completed)
  {
    return 1; // aborted by the user: an empty output, no error
  }
  if (nonFinite > 0)
  {
    vtkWarningMacro(<< nonFinite << " of " << plan.voxels << " voxels of '" << name
                    << "' have NaN or Inf values: they are set to 0 and marked in the point "
                       "array NonFiniteSample.");
  }
  if (replace)
  {
    image->GetPointData()->AddArray(flags);
  }
  AddFieldData(image->GetFieldData(), plan, ras);
  output->ShallowCopy(image);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkDTINiftiReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "OutputSpace: " << (this->OutputSpace == RAS ? "RAS" : "voxel space") << "\n";
  os << indent << "NonFiniteSamples: " << this->NonFiniteSamples << "\n";
  os << indent << "TensorLayout: " << this->TensorLayout << "\n";
  os << indent << "TensorFrame: " << this->TensorFrame << "\n";
  os << indent << "LayoutInformation: " << this->LayoutInformation << "\n";
}
