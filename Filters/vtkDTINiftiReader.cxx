#include "vtkDTINiftiReader.h"

#include "DTINifti.h"
#include "DTINiftiTensors.h"
#include "vtkDTIMemoryBudget.h"
#include "vtkDTINiftiReaderValues.h"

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

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <new>
#include <sstream>
#include <type_traits>

vtkStandardNewMacro(vtkDTINiftiReader);

namespace nii = dti::nifti;

namespace
{
using dtivtk::niftiio::FillArrays;
using dtivtk::niftiio::NonFiniteCounter;
using dtivtk::niftiio::PeakBytes;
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

namespace
{
// The numbers of an FSL text file, row by row; false with `error` for a token that is not a
// finite number or a file that cannot be opened.
bool ReadFslRows(const char* path, std::vector<std::vector<double>>& rows, std::string& error)
{
  std::ifstream in(path);
  if (!in)
  {
    error = std::string("cannot open '") + path + "'";
    return false;
  }
  std::string line;
  while (std::getline(in, line))
  {
    std::istringstream words(line);
    std::vector<double> row;
    std::string word;
    while (words >> word)
    {
      char* end = nullptr;
      const double value = std::strtod(word.c_str(), &end);
      if (end == word.c_str() || *end != '\0' || !std::isfinite(value))
      {
        error = std::string("'") + path + "' has '" + word + "' in row " +
          std::to_string(rows.size() + 1) + ", expected finite numbers";
        return false;
      }
      row.push_back(value);
    }
    if (!row.empty())
      rows.push_back(row);
  }
  return true;
}

// b-values and directions (FSL frame) of `volumes` volumes; false with `error`.
bool ReadFslScheme(const char* bvalPath, const char* bvecPath, int volumes,
  std::vector<double>& b, std::vector<Eigen::Vector3d>& g, std::string& error)
{
  std::vector<std::vector<double>> bRows, gRows;
  if (!ReadFslRows(bvalPath, bRows, error) || !ReadFslRows(bvecPath, gRows, error))
    return false;
  for (const auto& row : bRows)
    b.insert(b.end(), row.begin(), row.end());
  const std::size_t n = static_cast<std::size_t>(volumes);
  const bool threeRows = gRows.size() == 3 && gRows[0].size() == n && gRows[1].size() == n &&
    gRows[2].size() == n;
  const bool oneRowEach = gRows.size() == n &&
    std::all_of(gRows.begin(), gRows.end(),
      [](const std::vector<double>& row) { return row.size() == 3; });
  if (b.size() != n || (!threeRows && !oneRowEach))
  {
    error = "'" + std::string(bvalPath) + "' has " + std::to_string(b.size()) +
      " b-values and '" + bvecPath + "' " + std::to_string(gRows.size()) +
      " rows for a file of " + std::to_string(volumes) + " volumes: expected " +
      std::to_string(volumes) + " b-values and 3 rows of " + std::to_string(volumes) +
      " values (or " + std::to_string(volumes) + " rows of 3)";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i)
    g.push_back(threeRows ? Eigen::Vector3d(gRows[0][i], gRows[1][i], gRows[2][i])
                          : Eigen::Vector3d(gRows[i][0], gRows[i][1], gRows[i][2]));
  return true;
}
} // namespace

int vtkDTINiftiReader::EffectiveLayout() const
{
  const bool dwi = this->BValuesFile && *this->BValuesFile;
  return dwi && this->TensorLayout == 0 ? static_cast<int>(nii::Layout::NotTensor)
                                        : this->TensorLayout;
}

bool vtkDTINiftiReader::AddGradientScheme(const Plan& plan, int volumes, vtkImageData* image)
{
  const bool bval = this->BValuesFile && *this->BValuesFile;
  const bool bvec = this->BVectorsFile && *this->BVectorsFile;
  if (!bval && !bvec)
    return true;
  std::string error;
  std::vector<double> b;
  std::vector<Eigen::Vector3d> g;
  if (bval != bvec)
    error = std::string("only ") + (bval ? "BValuesFile" : "BVectorsFile") +
      " is set, expected both FSL files (.bval and .bvec) or neither";
  else if (plan.IsTensor())
    error = "it is read as a tensor file (Tensor Layout), expected a DWI series with "
            "BValuesFile and BVectorsFile (set Tensor Layout to Auto or Not A Tensor)";
  else
    ReadFslScheme(this->BValuesFile, this->BVectorsFile, volumes, b, g, error);
  if (!error.empty())
  {
    vtkErrorMacro("Cannot read the gradients of the NIfTI file '" << this->FileName << "': "
                                                                  << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
  }
  // FSL's frame into the output's axes, as for tensors (DTINiftiTensors.h): Q = R F into world,
  // then R^T for Voxel Space output.
  const Eigen::Matrix3d a = plan.matrix.topLeftCorner<3, 3>();
  Eigen::Matrix3d q = nii::FrameToWorld(nii::Frame::FslVoxel, a);
  if (this->OutputSpace != RAS)
    q = nii::PolarRotation(a).transpose() * q;
  vtkNew<vtkDoubleArray> bValues, gradients, nominal;
  bValues->SetName("DWIBValues");
  gradients->SetName("DWIGradients");
  gradients->SetNumberOfComponents(3);
  nominal->SetName("DWIBValue");
  for (std::size_t i = 0; i < b.size(); ++i)
  {
    const Eigen::Vector3d out = q * g[i];
    bValues->InsertNextValue(b[i]);
    gradients->InsertNextTuple3(out[0], out[1], out[2]);
  }
  nominal->InsertNextValue(*std::max_element(b.begin(), b.end()));
  vtkFieldData* fd = image->GetFieldData();
  fd->AddArray(nominal);
  fd->AddArray(bValues);
  fd->AddArray(gradients);
  return true;
}

vtkDTINiftiReader::vtkDTINiftiReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkDTINiftiReader::~vtkDTINiftiReader()
{
  this->SetFileName(nullptr);
  this->SetBValuesFile(nullptr);
  this->SetBVectorsFile(nullptr);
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
  if (!MakePlan(this->FileName, this->EffectiveLayout(), this->TensorFrame,
        this->OutputSpace == RAS, plan, error))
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
  file.SetProgress([this](double share) { this->UpdateProgress(0.2 * share); });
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

bool vtkDTINiftiReader::FillImage(const Plan& plan, const nii::Image& file,
  const std::unique_ptr<nii::Image> (&v)[3], const std::unique_ptr<nii::Image> (&l)[3],
  vtkImageData* image, bool& completed)
{
  const std::string name = this->FileName;
  const bool replace = this->NonFiniteSamples == REPLACE_WITH_ZERO;
  NonFiniteCounter bad;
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
    vtkErrorMacro("Not enough memory for the " << plan.voxels << " voxels of '" << name
                                               << "': expected a file that fits in memory.");
    this->SetErrorCode(vtkErrorCode::OutOfDiskSpaceError);
    return false;
  }
  const vtkIdType nonFinite = completed ? bad.Total() : 0;
  if (nonFinite > 0 && !replace)
  {
    vtkErrorMacro("The NIfTI file '"
      << name << "' has NaN or Inf values (or tensors beyond the float range once rotated) in "
      << nonFinite << " of " << plan.voxels
      << " voxels, expected finite values (set NonFiniteSamples to replace them with 0 "
         "instead).");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return false;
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
  return true;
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
  Plan plan; // the file is interpreted again: it may have changed since RequestInformation
  std::string error;
  nii::Image file;
  std::unique_ptr<nii::Image> v[3], l[3];
  if (!MakePlan(name, this->EffectiveLayout(), this->TensorFrame, ras, plan, error))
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
  bool completed = true;
  if (!this->FillImage(plan, file, v, l, image, completed))
  {
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  if (!completed)
  {
    return 1; // aborted by the user: an empty output, no error
  }
  AddFieldData(image->GetFieldData(), plan, ras);
  if (!this->AddGradientScheme(plan, static_cast<int>(plan.perVoxel), image))
  {
    this->DataFailedAt = this->GetMTime();
    return 1;
  }
  output->ShallowCopy(image);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkDTINiftiReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "BValuesFile: " << (this->BValuesFile ? this->BValuesFile : "(none)") << "\n";
  os << indent << "BVectorsFile: " << (this->BVectorsFile ? this->BVectorsFile : "(none)")
     << "\n";
  os << indent << "OutputSpace: " << (this->OutputSpace == RAS ? "RAS" : "voxel space") << "\n";
  os << indent << "NonFiniteSamples: " << this->NonFiniteSamples << "\n";
  os << indent << "TensorLayout: " << this->TensorLayout << "\n";
  os << indent << "TensorFrame: " << this->TensorFrame << "\n";
  os << indent << "LayoutInformation: " << this->LayoutInformation << "\n";
}
