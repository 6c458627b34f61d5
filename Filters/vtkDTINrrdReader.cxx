#include "vtkDTINrrdReader.h"

#include "DTINrrdGeometry.h"
#include "vtkDTITensorArrays.h"

#include <vtkAOSDataArrayTemplate.h>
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
#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtksys/SystemTools.hxx>

#include <teem/nrrd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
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
// Teem's error reporting (biff) and some of its state are global: one Teem call at a time.
std::mutex& TeemMutex()
{
  static std::mutex mutex;
  return mutex;
}

struct NrrdPtr
{
  Nrrd* nrrd = nrrdNew();
  ~NrrdPtr() { nrrdNuke(this->nrrd); }
};

// Teem's error text (several lines, innermost last), joined into one line.
std::string TakeTeemError()
{
  char* text = biffGetDone(NRRD);
  std::string message = text ? text : "";
  free(text);
  std::string line;
  for (const std::string& part : vtksys::SystemTools::SplitString(message, '\n'))
  {
    const std::size_t first = part.find_first_not_of(" \t\r");
    const std::size_t last = part.find_last_not_of(" \t\r");
    const std::string trimmed =
      first == std::string::npos ? std::string() : part.substr(first, last - first + 1);
    if (!trimmed.empty())
    {
      line += (line.empty() ? "" : "; ") + trimmed;
    }
  }
  return line.empty() ? "unknown Teem error" : line;
}

// The byte count a detached data file must hold: raw files by their size, gzip files by
// their trailer (ISIZE, the uncompressed size modulo 2^32 of a single-member gzip stream, which
// is what Teem, Slicer and ITK write), text files by a lower bound. Teem itself reads the first bytes of a longer file
// without complaint, which would pass on a header whose "sizes" are wrong. Returns false with
// `error` on a mismatch; files it cannot check (skips, several data files) pass.
bool CheckDataFileSize(
  const char* fileName, const Nrrd* nrrd, const NrrdIoState* io, std::string& error)
{
  const bool raw = io->encoding == nrrdEncodingRaw;
  const bool gzip = io->encoding == nrrdEncodingGzip;
  const bool ascii = io->encoding == nrrdEncodingAscii;
  const bool hex = io->encoding == nrrdEncodingHex;
  // (io->byteSkip is reset once the data file is opened: the header's "seen" flags tell.)
  // Data attached to the header (no "data file"): only a gzip stream, which runs to the end
  // of the file, can be checked (Teem 1.12 also leaks its zlib state on truncated gzip data,
  // which this check avoids for the common case).
  const bool attached = io->dataFNArr->len == 0;
  if ((!raw && !gzip && !ascii && !hex) || (attached && !gzip) ||
    (!attached && io->dataFNArr->len != 1) || io->seen[nrrdField_byte_skip] ||
    io->seen[nrrdField_line_skip] || nrrd->type == nrrdTypeBlock ||
    (!attached && (!io->dataFN || !io->dataFN[0])))
  {
    return true;
  }
  std::string dataFile = attached ? std::string(fileName) : std::string(io->dataFN[0]);
  if (!attached && !vtksys::SystemTools::FileIsFullPath(dataFile) && io->path)
  {
    dataFile = std::string(io->path) + "/" + dataFile;
  }
  if (!vtksys::SystemTools::FileExists(dataFile, true))
  {
    return true; // Teem's open check said it all
  }
  const unsigned long long expected =
    static_cast<unsigned long long>(nrrdElementNumber(nrrd)) * nrrdElementSize(nrrd);
  const unsigned long long bytes = vtksys::SystemTools::FileLength(dataFile);
  if (raw && bytes != expected)
  {
    error = "the data file '" + dataFile + "' has " + std::to_string(bytes) +
      " bytes, but the header's sizes and type need " + std::to_string(expected);
    return false;
  }
  // Text encodings cannot hold more than one value per 2 bytes (ascii: digit and separator)
  // or one byte per 2 characters (hex): checked before Teem allocates what the sizes claim.
  const unsigned long long values = static_cast<unsigned long long>(nrrdElementNumber(nrrd));
  if ((ascii && values > bytes / 2 + 1) || (hex && 2 * expected > bytes))
  {
    error = "the " + std::string(ascii ? "ascii" : "hex") + " data file '" + dataFile +
      "' has only " + std::to_string(bytes) + " bytes, too few for the " +
      std::to_string(values) + " values the header's sizes give";
    return false;
  }
  if (gzip && bytes >= 18)
  {
    std::ifstream in(dataFile, std::ios::binary);
    unsigned char trailer[4] = { 0, 0, 0, 0 };
    in.seekg(-4, std::ios::end);
    if (in.read(reinterpret_cast<char*>(trailer), 4))
    {
      const unsigned long long isize = trailer[0] | (trailer[1] << 8) | (trailer[2] << 16) |
        (static_cast<unsigned long long>(trailer[3]) << 24);
      if (isize != (expected & 0xffffffffULL))
      {
        error = "the gzip data file '" + dataFile + "' says (in its trailer) that it holds " +
          std::to_string(isize) + " bytes, but the header's sizes and type need " +
          std::to_string(expected) + ": the file is truncated or the sizes are wrong";
        return false;
      }
    }
  }
  return true;
}

// Loads `fileName` into `nrrd` (only the header, checking that the data files open and have
// the right size, when headerOnly).
bool LoadNrrd(const char* fileName, bool headerOnly, Nrrd* nrrd, std::string& error)
{
  std::lock_guard<std::mutex> lock(TeemMutex());
  NrrdIoState* io = nrrdIoStateNew();
  nrrdIoStateSet(io, nrrdIoStateSkipData, headerOnly ? AIR_TRUE : AIR_FALSE);
  bool ok = true;
  if (nrrdLoad(nrrd, fileName, io))
  {
    error = TakeTeemError();
    ok = false;
  }
  else if (headerOnly)
  {
    ok = CheckDataFileSize(fileName, nrrd, io, error);
  }
  nrrdIoStateNix(io);
  return ok;
}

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

int VtkTypeOf(int nrrdType)
{
  switch (nrrdType)
  {
    case nrrdTypeChar:
      return VTK_SIGNED_CHAR;
    case nrrdTypeUChar:
      return VTK_UNSIGNED_CHAR;
    case nrrdTypeShort:
      return VTK_SHORT;
    case nrrdTypeUShort:
      return VTK_UNSIGNED_SHORT;
    case nrrdTypeInt:
      return VTK_INT;
    case nrrdTypeUInt:
      return VTK_UNSIGNED_INT;
    case nrrdTypeLLong:
      return VTK_LONG_LONG;
    case nrrdTypeULLong:
      return VTK_UNSIGNED_LONG_LONG;
    case nrrdTypeFloat:
      return VTK_FLOAT;
    default:
      return VTK_DOUBLE;
  }
}

// Where sample (voxel p = i + nx (j + ny k), component c) lies in the file's array.
struct Addressing
{
  std::size_t dims[3];
  std::size_t spatialStride[3];
  std::size_t componentStride = 0;
  std::size_t components = 1;

  Addressing(const Nrrd* nrrd, const nrrdcore::Interpretation& g)
  {
    std::vector<std::size_t> stride(nrrd->dim, 1);
    for (unsigned int a = 1; a < nrrd->dim; ++a)
      stride[a] = stride[a - 1] * nrrd->axis[a - 1].size;
    for (int s = 0; s < 3; ++s)
    {
      this->dims[s] = g.dimensions[s];
      this->spatialStride[s] = g.spatialAxes[s] >= 0 ? stride[g.spatialAxes[s]] : 0;
    }
    if (g.componentAxis >= 0)
    {
      this->componentStride = stride[g.componentAxis];
    }
    this->components = g.components;
  }

  std::size_t Points() const { return this->dims[0] * this->dims[1] * this->dims[2]; }

  std::size_t Base(std::size_t p) const
  {
    const std::size_t i = p % this->dims[0];
    const std::size_t j = (p / this->dims[0]) % this->dims[1];
    const std::size_t k = p / (this->dims[0] * this->dims[1]);
    return i * this->spatialStride[0] + j * this->spatialStride[1] + k * this->spatialStride[2];
  }
};

template <typename T>
bool IsFiniteSample(T v)
{
  return std::isfinite(static_cast<double>(v));
}

// Runs work(begin, end) over [0, n) in blocks, each in parallel, with progress and abort
// between blocks. Every voxel is a pure function of the file, so threads do not matter.
template <typename Work>
bool ForBlocks(vtkAlgorithm* algorithm, std::size_t n, Work&& work)
{
  const vtkIdType total = static_cast<vtkIdType>(n);
  const vtkIdType blocks = std::max<vtkIdType>(1, std::min<vtkIdType>(20, total / 200000));
  for (vtkIdType b = 0; b < blocks; ++b)
  {
    if (algorithm->CheckAbort())
    {
      return false;
    }
    vtkSMPTools::For(b * total / blocks, (b + 1) * total / blocks, work);
    algorithm->UpdateProgress(0.2 + 0.8 * static_cast<double>(b + 1) / blocks);
  }
  return true;
}

// Counts voxels with a NaN or Inf sample per thread.
struct NonFiniteCounter
{
  vtkSMPThreadLocal<vtkIdType> counts;
  NonFiniteCounter()
    : counts(0)
  {
  }
  vtkIdType Total()
  {
    vtkIdType total = 0;
    for (vtkIdType c : this->counts)
      total += c;
    return total;
  }
};

// Copies every component of every voxel in the file's sample type (scalars, lists, DWI).
template <typename T>
vtkSmartPointer<vtkDataArray> CopyComponents(const T* data, const Addressing& at, bool replace,
  unsigned char* flags, NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  auto array = vtkSmartPointer<vtkAOSDataArrayTemplate<T>>::New();
  array->SetNumberOfComponents(static_cast<int>(at.components));
  array->SetNumberOfTuples(static_cast<vtkIdType>(at.Points()));
  T* out = array->GetPointer(0);
  const std::size_t nc = at.components;
  auto work = [&](vtkIdType begin, vtkIdType end) {
    vtkIdType& count = bad.counts.Local();
    for (vtkIdType p = begin; p < end; ++p)
    {
      const std::size_t base = at.Base(static_cast<std::size_t>(p));
      T* voxel = out + static_cast<std::size_t>(p) * nc;
      bool finite = true;
      for (std::size_t c = 0; c < nc; ++c)
      {
        voxel[c] = data[base + c * at.componentStride];
        finite = finite && IsFiniteSample(voxel[c]);
      }
      if (!finite)
      {
        ++count;
        if (replace)
          std::fill(voxel, voxel + nc, T(0));
      }
      if (flags)
        flags[p] = finite ? 0 : 1;
    }
  };
  if (!ForBlocks(algorithm, at.Points(), work))
  {
    return nullptr;
  }
  return array;
}

// Rotated vectors or tensors (and the mask), in float for float and integer files, in double
// for double files. A voxel with a NaN or Inf sample, or whose rotated values leave the output
// type's range, becomes 0 (kept only in replace mode: otherwise the caller drops the output).
template <typename T, typename Out>
bool ConvertOriented(const T* data, const Addressing& at, nrrdcore::Content content,
  const Eigen::Matrix3d& rotation, Out* values, Out* mask, unsigned char* flags,
  NonFiniteCounter& bad, vtkAlgorithm* algorithm)
{
  const bool tensor = nrrdcore::IsTensor(content);
  const int outComponents = tensor ? 9 : 3;
  const std::size_t nc = at.components;
  const double largest = static_cast<double>(std::numeric_limits<Out>::max());
  auto work = [&](vtkIdType begin, vtkIdType end) {
    vtkIdType& count = bad.counts.Local();
    double in[10];
    double out[9];
    for (vtkIdType p = begin; p < end; ++p)
    {
      const std::size_t base = at.Base(static_cast<std::size_t>(p));
      bool finite = true;
      for (std::size_t c = 0; c < nc; ++c)
      {
        in[c] = static_cast<double>(data[base + c * at.componentStride]);
        finite = finite && std::isfinite(in[c]);
      }
      double confidence = 1.0;
      if (finite)
      {
        if (tensor)
        {
          nrrdcore::ConvertTensor(in, content, rotation, out, confidence);
        }
        else
        {
          Eigen::Map<Eigen::Vector3d> rotated(out);
          rotated = rotation * Eigen::Vector3d(in[0], in[1], in[2]);
        }
        // A finite float near its largest value can leave the float range once rotated
        // (found by the fuzzer): such a voxel counts as non-finite too.
        for (int c = 0; c < outComponents; ++c)
          finite = finite && std::abs(out[c]) <= largest;
      }
      if (!finite)
      {
        ++count;
        std::fill(out, out + outComponents, 0.0);
        confidence = 0.0;
      }
      for (int c = 0; c < outComponents; ++c)
        values[outComponents * p + c] = static_cast<Out>(out[c]);
      if (mask)
        mask[p] = static_cast<Out>(confidence);
      if (flags)
        flags[p] = finite ? 0 : 1;
    }
  };
  return ForBlocks(algorithm, at.Points(), work);
}

template <typename Fn>
void DispatchType(int nrrdType, const void* data, Fn&& fn)
{
  switch (nrrdType)
  {
    case nrrdTypeChar:
      fn(static_cast<const signed char*>(data));
      break;
    case nrrdTypeUChar:
      fn(static_cast<const unsigned char*>(data));
      break;
    case nrrdTypeShort:
      fn(static_cast<const short*>(data));
      break;
    case nrrdTypeUShort:
      fn(static_cast<const unsigned short*>(data));
      break;
    case nrrdTypeInt:
      fn(static_cast<const int*>(data));
      break;
    case nrrdTypeUInt:
      fn(static_cast<const unsigned int*>(data));
      break;
    case nrrdTypeLLong:
      fn(static_cast<const long long*>(data));
      break;
    case nrrdTypeULLong:
      fn(static_cast<const unsigned long long*>(data));
      break;
    case nrrdTypeFloat:
      fn(static_cast<const float*>(data));
      break;
    default:
      fn(static_cast<const double*>(data));
      break;
  }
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
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No file name: set FileName to a .nrrd or .nhdr file.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return 1;
  }
  NrrdPtr header;
  std::string error;
  if (!LoadNrrd(this->FileName, true, header.nrrd, error))
  {
    vtkErrorMacro("Cannot read the NRRD file '" << this->FileName << "': " << error << ".");
    this->SetErrorCode(vtkErrorCode::FileFormatError);
    return 1;
  }
  Plan plan;
  if (!MakePlan(header.nrrd, OptionsOf(this->OutputSpace, this->ApplyMeasurementFrame != 0),
        plan, error))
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
  const bool replace = this->NonFiniteSamples == REPLACE_WITH_ZERO;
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

  // The flag array exists only when it can be needed (floating samples, replace mode).
  vtkSmartPointer<vtkUnsignedCharArray> flags;
  if (replace && floating)
  {
    flags = vtkSmartPointer<vtkUnsignedCharArray>::New();
    flags->SetName("NonFiniteSample");
    flags->SetNumberOfTuples(points);
  }
  unsigned char* flagPtr = flags ? flags->GetPointer(0) : nullptr;
  NonFiniteCounter bad;
  bool completed = true;
  try
  {
    const nrrdcore::Content content = g.content;
    if (nrrdcore::IsTensor(content) || content == nrrdcore::Content::Vector3)
    {
      const bool tensor = nrrdcore::IsTensor(content);
      vtkSmartPointer<vtkDataArray> values, mask;
      if (plan.sampleType == nrrdTypeDouble)
      {
        values = vtkSmartPointer<vtkDoubleArray>::New();
        mask = vtkSmartPointer<vtkDoubleArray>::New();
      }
      else
      {
        values = vtkSmartPointer<vtkFloatArray>::New();
        mask = vtkSmartPointer<vtkFloatArray>::New();
      }
      values->SetName(tensor ? dtivtk::kTensors : "Vectors");
      values->SetNumberOfComponents(tensor ? 9 : 3);
      values->SetNumberOfTuples(points);
      const bool masked = nrrdcore::IsMasked(content);
      if (masked)
      {
        mask->SetName("Mask");
        mask->SetNumberOfTuples(points);
      }
      DispatchType(plan.sampleType, file.nrrd->data, [&](auto* data) {
        if (plan.sampleType == nrrdTypeDouble)
        {
          completed = ConvertOriented(data, at, content, g.valueRotation,
            vtkDoubleArray::SafeDownCast(values)->GetPointer(0),
            masked ? vtkDoubleArray::SafeDownCast(mask)->GetPointer(0) : nullptr, flagPtr, bad,
            this);
        }
        else
        {
          completed = ConvertOriented(data, at, content, g.valueRotation,
            vtkFloatArray::SafeDownCast(values)->GetPointer(0),
            masked ? vtkFloatArray::SafeDownCast(mask)->GetPointer(0) : nullptr, flagPtr, bad,
            this);
        }
      });
      if (tensor)
        image->GetPointData()->SetTensors(values);
      else
        image->GetPointData()->SetVectors(values);
      if (masked)
        image->GetPointData()->AddArray(mask);
    }
    else
    {
      vtkSmartPointer<vtkDataArray> values;
      DispatchType(plan.sampleType, file.nrrd->data,
        [&](auto* data) { values = CopyComponents(data, at, replace, flagPtr, bad, this); });
      completed = values != nullptr;
      if (values)
      {
        values->SetName(plan.isDwi ? "DWI" : "ImageScalars");
        image->GetPointData()->SetScalars(values);
      }
    }
  }
  catch (const std::bad_alloc&)
  {
    vtkErrorMacro("Not enough memory for the " << points << " voxels x " << g.components
                                               << " components of '" << this->FileName << "'.");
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

  // What was applied, for the user and for later filters.
  vtkFieldData* fd = image->GetFieldData();
  AddString(fd, "FileSpace", { nrrdcore::SpaceName(g.fileSpace) });
  AddString(fd, "OutputSpace", { nrrdcore::SpaceName(g.outputSpace) });
  AddString(fd, "FileKind",
    { g.componentAxis >= 0 ? nrrdcore::KindName(static_cast<nrrdcore::AxisKind>(
                               file.nrrd->axis[g.componentAxis].kind))
                           : "scalar" });
  AddString(fd, "Centerings",
    { CenteringName(file.nrrd, g.spatialAxes[0]), CenteringName(file.nrrd, g.spatialAxes[1]),
      CenteringName(file.nrrd, g.spatialAxes[2]) });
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
