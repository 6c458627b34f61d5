// DTITrkWrite.cxx: the TrackVis .trk writer (the reader is DTITrk.cxx): a little-endian version 2
// header from the tractogram's reference grid and array names (nibabel's "name\0width"), then
// each streamline's points through the inverse of the reader's voxmm -> RAS affine (in double,
// rounded once to float32) with their scalars, and its properties.
#include "DTITractogram.h"

#include "DTITractogramBytes.h"
#include "DTITrkLayout.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace dti
{
namespace
{
using namespace tractbytes;
using namespace trk;

// Writes `name` (nibabel's encode_value_in_name: "name\0width" when width > 1) into 20 bytes.
bool PutName(unsigned char* at, const std::string& name, int width, const std::string& path,
  std::string& error)
{
  std::string field = name;
  if (width > 1)
    field += std::string(1, '\0') + std::to_string(width);
  if (field.size() > kNameBytes || name.find('\0') != std::string::npos)
  {
    error = "cannot write " + path + ": the array name '" + name +
      "' does not fit the 20 bytes of a .trk name" + (width > 1 ? " (with its width)" : "");
    return false;
  }
  std::memcpy(at, field.data(), field.size());
  return true;
}

bool PutNames(unsigned char* h, std::size_t countAt, std::size_t namesAt,
  const std::vector<TractArray>& arrays, std::size_t tuples, const std::string& path,
  std::string& error)
{
  if (arrays.size() > kMaxNames)
  {
    error = "cannot write " + path + ": " + std::to_string(arrays.size()) +
      " arrays, a .trk names 10 scalars and 10 properties at most";
    return false;
  }
  int total = 0;
  for (std::size_t k = 0; k < arrays.size(); ++k)
  {
    const TractArray& a = arrays[k];
    if (a.components < 1 || a.Tuples() != tuples)
    {
      error = "cannot write " + path + ": '" + a.name + "' has " + std::to_string(a.Tuples()) +
        " tuples, expected " + std::to_string(tuples);
      return false;
    }
    if (!PutName(h + namesAt + kNameBytes * k, a.name, a.components, path, error))
      return false;
    total += a.components;
  }
  if (total > std::numeric_limits<std::int16_t>::max())
  {
    error = "cannot write " + path + ": too many components";
    return false;
  }
  const std::int16_t count = static_cast<std::int16_t>(total);
  std::memcpy(h + countAt, &count, 2);
  return true;
}

// The 1000-byte header, little-endian (only on little-endian hosts: checked by the caller).
bool HeaderBytes(const Tractogram& in, const std::string& path, unsigned char* h,
  std::string& error)
{
  std::memset(h, 0, kHeaderSize);
  std::memcpy(h, "TRACK", 5);
  const TractReference& ref = in.reference;
  for (int i = 0; i < 3; ++i)
  {
    if (ref.dimensions[i] < 0 || ref.dimensions[i] > std::numeric_limits<std::int16_t>::max())
    {
      error = "cannot write " + path + ": dimension " + std::to_string(ref.dimensions[i]) +
        " does not fit the int16 of a .trk header";
      return false;
    }
    const std::int16_t d = static_cast<std::int16_t>(ref.dimensions[i]);
    std::memcpy(h + kDim + 2 * i, &d, 2);
    const float vs = static_cast<float>(ref.voxelSize[i]);
    std::memcpy(h + kVoxelSize + 4 * i, &vs, 4);
  }
  for (int i = 0; i < 16; ++i)
  {
    const float v = static_cast<float>(ref.voxelToRas[i]);
    std::memcpy(h + kVoxToRas + 4 * i, &v, 4);
  }
  std::memcpy(h + kVoxelOrder, ref.voxelOrder.data(), std::min<std::size_t>(3, ref.voxelOrder.size()));
  if (!PutNames(h, kNScalars, kScalarNames, in.pointData, in.Vertices(), path, error) ||
    !PutNames(h, kNProperties, kPropertyNames, in.cellData, in.Streamlines(), path, error))
    return false;
  if (in.Streamlines() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    error = "cannot write " + path + ": more streamlines than the int32 n_count holds";
    return false;
  }
  const std::int32_t count = static_cast<std::int32_t>(in.Streamlines()), version = 2,
                     size = 1000;
  std::memcpy(h + kNCount, &count, 4);
  std::memcpy(h + kVersion, &version, 4);
  std::memcpy(h + kHdrSize, &size, 4);
  return true;
}
// Each streamline: n, its points (voxmm) with their scalars, its properties.
bool WriteRecords(OutputFile& file, const Tractogram& in, const Matrix4& toTrackvis,
  const std::string& path, std::string& error)
{
  std::vector<float> record;
  for (std::size_t s = 0; s < in.Streamlines(); ++s)
  {
    record.clear();
    const std::size_t begin = in.offsets[s], end = in.offsets[s + 1];
    if (end - begin > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    {
      error = "cannot write " + path + ": streamline " + std::to_string(s) + " is too long";
      return false;
    }
    const std::int32_t n = static_cast<std::int32_t>(end - begin);
    file.Write(&n, 4);
    for (std::size_t v = begin; v < end; ++v)
    {
      const double p[3] = { ValueAt(in.positions, 3 * v), ValueAt(in.positions, 3 * v + 1),
        ValueAt(in.positions, 3 * v + 2) };
      for (int r = 0; r < 3; ++r)
      {
        const float q = static_cast<float>(toTrackvis(r, 0) * p[0] + toTrackvis(r, 1) * p[1] +
          toTrackvis(r, 2) * p[2] + toTrackvis(r, 3));
        if (!std::isfinite(q))
        {
          error = "cannot write " + path + ": point " + std::to_string(v - begin) +
            " of streamline " + std::to_string(s) + " is not finite in the .trk's voxmm float32";
          return false;
        }
        record.push_back(q);
      }
      for (const TractArray& a : in.pointData)
        for (int c = 0; c < a.components; ++c)
          record.push_back(a.As<float>()[v * a.components + c]);
    }
    for (const TractArray& a : in.cellData)
      for (int c = 0; c < a.components; ++c)
        record.push_back(a.As<float>()[s * a.components + c]);
    file.Write(record.data(), 4 * record.size());
  }
  return true;
}
} // namespace

bool WriteTrk(const std::string& path, const Tractogram& in, std::string& error,
  const TractWriteOptions&)
{
  if (!HostIsLittleEndian())
  {
    error = "cannot write " + path + ": .trk writing is implemented for little-endian hosts";
    return false;
  }
  if (!in.reference.valid)
  {
    error = "cannot write " + path + ": no reference geometry (dimensions, voxel size, "
                                     "vox_to_ras) for the .trk header";
    return false;
  }
  if (in.positions.components != 3 || !CheckOffsets(in, path, error))
  {
    if (error.empty())
      error = "cannot write " + path + ": the points are not triplets";
    return false;
  }
  for (const auto* arrays : { &in.pointData, &in.cellData })
    for (const TractArray& a : *arrays)
      if (a.type != TractValueType::Float32)
      {
        error = "cannot write " + path + ": '" + a.name +
          "' is not float32, the only value type of .trk scalars and properties";
        return false;
      }
  Matrix4 toRas;
  std::string why;
  unsigned char header[kHeaderSize];
  if (!TrackvisToRas(in.reference, toRas, why) || !HeaderBytes(in, path, header, error))
  {
    if (error.empty())
      error = "cannot write " + path + ": the reference geometry is unusable: " + why;
    return false;
  }
  const Eigen::Matrix3d linear = toRas.topLeftCorner<3, 3>();
  if (!(std::abs(linear.determinant()) > 0))
  {
    error = "cannot write " + path + ": the reference's vox_to_ras is singular";
    return false;
  }
  const Matrix4 toTrackvis = toRas.inverse();
  OutputFile file;
  if (!file.Open(path, error))
    return false;
  file.Write(header, kHeaderSize);
  if (!WriteRecords(file, in, toTrackvis, path, error))
    return false;
  return file.Close(error);
}
} // namespace dti
