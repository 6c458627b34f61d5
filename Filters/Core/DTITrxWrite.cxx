// DTITrxWrite.cxx: the .trx writer (dti::WriteTrx, see DTITractogram.h).
//
// What trx-python reads and memory-maps: an uncompressed zip (stored entries, DTIZip.h) holding
// header.json (DIMENSIONS, VOXEL_TO_RASMM, NB_VERTICES, NB_STREAMLINES), positions.3.float32
// (float64 kept), offsets.uint32 with N + 1 entries (trx-python refuses N; uint64 on request or
// when the vertex count needs it), dpv/NAME[.N].dtype and dps/NAME[.N].dtype in the arrays'
// own types, groups/NAME.uint32. The file is written beside the target and renamed over it at
// the end, so that a failed write never leaves half a .trx under the name.
#include "DTIJson.h"
#include "DTITractogram.h"
#include "DTITrxNames.h"
#include "DTIZip.h"

#include <cstdio>
#include <limits>
#include <set>

namespace dti
{
namespace
{
bool Check(const Tractogram& in, const std::string& path, std::string& error)
{
  const TractArray& p = in.positions;
  if (p.components != 3 || (p.type != TractValueType::Float32 && p.type != TractValueType::Float64))
  {
    error = path + ": positions must have 3 components, float32 or float64";
    return false;
  }
  const std::size_t n = in.Streamlines();
  if (in.offsets.Size() == 0 ? in.Vertices() != 0
                             : in.offsets[0] != 0 || in.offsets[n] != in.Vertices())
  {
    error = path + ": the offsets do not span the " + std::to_string(in.Vertices()) +
      " vertices (they must start at 0 and end at the vertex count)";
    return false;
  }
  for (std::size_t i = 1; i <= n; ++i)
    if (in.offsets[i] < in.offsets[i - 1])
    {
      error = path + ": offset " + std::to_string(i) + " is less than the one before it";
      return false;
    }
  // Names become file names, split on '.' by every .trx reader: no '.' or '/' in them, and one
  // file a name in each folder.
  const auto names = [&](const std::vector<TractArray>& arrays, std::size_t tuples,
                       const char* what) {
    std::set<std::string> seen;
    for (const TractArray& a : arrays)
    {
      const char* why = a.name.empty()                                  ? "is empty"
        : a.name.find_first_of("./\\") != std::string::npos ? "has '.', '/' or '\\', which a .trx file name cannot hold"
        : !seen.insert(a.name).second                          ? "is used twice"
                                                               : nullptr;
      if (why)
      {
        error = path + ": the " + what + " array name '" + a.name + "' " + why + "; rename the array";
        return false;
      }
      if (a.components < 1 || a.Tuples() != tuples ||
        a.bytes.Size() != tuples * a.components * SizeOf(a.type))
      {
        error = path + ": the " + what + " array '" + a.name + "' has " +
          std::to_string(a.Tuples()) + " tuples, not " + std::to_string(tuples);
        return false;
      }
    }
    return true;
  };
  std::set<std::string> groups;
  for (const TractGroup& g : in.groups)
  {
    if (g.name.empty() || g.name.find_first_of("./\\") != std::string::npos ||
      !groups.insert(g.name).second)
    {
      error = path + ": the group name '" + g.name + "' is empty, used twice or holds '.', '/' "
                                                      "or '\\'; rename the group";
      return false;
    }
    for (std::size_t i = 0; i < g.members.Size(); ++i)
      if (g.members[i] >= n)
      {
        error = path + ": group '" + g.name + "' names streamline " +
          std::to_string(g.members[i]) + " of " + std::to_string(n);
        return false;
      }
  }
  return names(in.pointData, in.Vertices(), "point") &&
    names(in.cellData, in.Streamlines(), "cell");
}

std::string Header(const Tractogram& in)
{
  const TractReference& ref = in.reference;
  static const TractReference identity;
  const TractReference& use = ref.valid ? ref : identity;
  json::Value header;
  header.kind = json::Value::Kind::Object;
  std::vector<json::Value> rows;
  for (int r = 0; r < 4; ++r)
  {
    std::vector<json::Value> row;
    for (int c = 0; c < 4; ++c)
      row.push_back(json::Number(use.voxelToRas[r * 4 + c]));
    rows.push_back(json::Array(std::move(row)));
  }
  header.members.emplace_back("VOXEL_TO_RASMM", json::Array(std::move(rows)));
  header.members.emplace_back("DIMENSIONS",
    json::Array({ json::Number(use.dimensions[0]), json::Number(use.dimensions[1]),
      json::Number(use.dimensions[2]) }));
  header.members.emplace_back("NB_VERTICES", json::Number(static_cast<double>(in.Vertices())));
  header.members.emplace_back(
    "NB_STREAMLINES", json::Number(static_cast<double>(in.Streamlines())));
  return json::Write(header);
}

std::string FileName(const TractArray& a)
{
  return a.name + (a.components > 1 ? "." + std::to_string(a.components) : std::string()) + "." +
    trx::TypeName(a.type);
}

bool Entry(zip::Writer& zip, const std::string& name, const void* data, std::size_t size,
  std::string& error)
{
  return zip.Begin(name, size, error) && zip.Write(data, size, error) && zip.End(error);
}

bool Offsets(zip::Writer& zip, const Tractogram& in, bool wide, std::string& error)
{
  const std::size_t n = in.offsets.Size();
  if (wide)
    return Entry(zip, "offsets.uint64", in.offsets.Data(), n * 8, error);
  if (!zip.Begin("offsets.uint32", n * 4, error))
    return false;
  std::uint32_t buffer[4096];
  for (std::size_t at = 0; at < n; at += 4096)
  {
    const std::size_t m = std::min<std::size_t>(4096, n - at);
    for (std::size_t i = 0; i < m; ++i)
      buffer[i] = static_cast<std::uint32_t>(in.offsets[at + i]);
    if (!zip.Write(buffer, m * 4, error))
      return false;
  }
  return zip.End(error);
}

bool Write(zip::Writer& zip, const Tractogram& in, const TractWriteOptions& options,
  std::string& error)
{
  const std::string header = Header(in);
  if (!Entry(zip, "header.json", header.data(), header.size(), error))
    return false;
  const TractArray& p = in.positions;
  if (!Entry(zip, p.type == TractValueType::Float64 ? "positions.3.float64" : "positions.3.float32",
        p.bytes.Data(), p.bytes.Size(), error))
    return false;
  const bool wide = options.offsets64 ||
    in.Vertices() > std::numeric_limits<std::uint32_t>::max();
  if (!Offsets(zip, in, wide, error))
    return false;
  for (const TractArray& a : in.pointData)
    if (!Entry(zip, "dpv/" + FileName(a), a.bytes.Data(), a.bytes.Size(), error))
      return false;
  for (const TractArray& a : in.cellData)
    if (!Entry(zip, "dps/" + FileName(a), a.bytes.Data(), a.bytes.Size(), error))
      return false;
  for (const TractGroup& g : in.groups)
    if (!Entry(zip, "groups/" + g.name + ".uint32", g.members.Data(), g.members.Size() * 4, error))
      return false;
  return zip.Finish(error);
}
} // namespace

bool WriteTrx(const std::string& path, const Tractogram& in, std::string& error,
  const TractWriteOptions& options)
{
  if (!Check(in, path, error))
    return false;
  const std::string partial = path + ".partial";
  bool ok;
  {
    zip::Writer zip;
    ok = zip.Open(partial, error) && Write(zip, in, options, error);
  }
  if (ok && std::rename(partial.c_str(), path.c_str()) != 0)
  {
    error = "cannot write " + path + ": renaming " + partial + " over it failed";
    ok = false;
  }
  if (!ok)
    std::remove(partial.c_str());
  return ok;
}
} // namespace dti
