// DTITrx.cxx: the .trx reader (tee-ar-ex; a zip file or a directory), see DTITractogram.h.
//
// Layout (trx-python trx_file_memmap.py, the specification page): header.json with
// NB_STREAMLINES, NB_VERTICES, DIMENSIONS, VOXEL_TO_RASMM; positions.3.float16|32|64 (RAS mm);
// offsets.uint32|uint64, N start indices (the specification) or N + 1 (trx-python's files);
// dpv/NAME[.N].dtype, dps/NAME[.N].dtype, groups/NAME.uint32, dpg/GROUP/NAME.dtype (ignored
// with a warning: the contract has no per-group data). Little-endian, C order.
//
// Every entry's size is checked against the header's counts before anything is allocated, so a
// header claiming 10^12 streamlines fails on the size of offsets, not in the allocator. Stored
// entries (and the files of the directory form) are copied once, from the page cache into the
// output columns, in chunks that are checked while they are still in the cache (positions must
// be finite) and between which progress is reported; deflated entries are inflated (DTIZip.h)
// straight into the column when no conversion is needed.
#include "DTIJson.h"
#include "DTIMappedFile.h"
#include "DTIMemoryBudget.h"
#include "DTITractogram.h"
#include "DTITrxFiles.h"
#include "DTITrxNames.h"
#include "DTIZip.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <sys/stat.h>

namespace dti
{
namespace
{
using trx::Descriptor;
using trx::Item;
constexpr std::size_t Chunk = std::size_t(1) << 20; // bytes copied between checks (in L2)
constexpr std::uint64_t AnyCount = ~std::uint64_t(0);


/// An item recognised as an array, its sizes checked against the header.
bool IsInteger(TractValueType type)
{
  return type != TractValueType::Float32 && type != TractValueType::Float64;
}

struct Planned
{
  const Item* item = nullptr;
  std::string name;
  trx::FileType type;
  std::uint64_t components = 1, tuples = 0;
};


class Loader
{
public:
  Loader(const std::string& name, const TractReadOptions& options)
    : Name(name)
    , Options(options)
  {
  }
  bool Build(const std::vector<Item>& items, Tractogram& out, std::string& error);

private:
  void Warn(const std::string& text)
  {
    if (this->Options.warnings)
      this->Options.warnings->push_back(this->Name + ": " + text);
  }
  bool Fail(std::string& error, const std::string& text)
  {
    error = this->Name + ": " + text;
    return false;
  }
  struct Plans
  {
    Planned positions, offsets;
    std::vector<Planned> dpv, dps, groups;
  };
  bool PlanRoot(const Item& item, Plans& plans, std::string& error);
  bool PlanAll(const std::vector<Item>& items, const Item* header, Plans& plans,
    std::string& error);
  bool ReadHeader(const Item& item, Tractogram& out, std::string& error);
  bool ReadReference(const json::Value& header, Tractogram& out, std::string& error);
  /// `tuples` AnyCount: whatever the size holds. `rule`, when set, says what the name must be,
  /// and `fits` checks it before the sizes are compared.
  bool Plan(const Item& item, std::uint64_t tuples, const char* what, Planned& plan,
    std::string& error, const char* rule = nullptr, bool (*fits)(const Planned&) = nullptr);
  bool Bytes(const Item& item, const unsigned char*& data, Column<unsigned char>& inflated,
    MappedFile& mapped, std::string& error);
  bool Load(const Planned& plan, TractArray& out, bool finite, std::string& error);
  bool LoadOffsets(const Planned& plan, Tractogram& out, std::string& error);
  bool LoadGroup(const Planned& plan, Tractogram& out, std::string& error);
  bool Progress(std::uint64_t bytes, std::string& error)
  {
    this->Done += bytes;
    if (this->Options.progress && this->Total > 0 &&
      !this->Options.progress(std::min(1.0, static_cast<double>(this->Done) / this->Total)))
    {
      error = "aborted";
      return false;
    }
    return true;
  }

  std::string Name;
  const TractReadOptions& Options;
  std::uint64_t Streamlines = 0, Vertices = 0;
  std::uint64_t Total = 0, Done = 0;
};

bool Loader::ReadHeader(const Item& item, Tractogram& out, std::string& error)
{
  const unsigned char* data = nullptr;
  Column<unsigned char> inflated;
  MappedFile mapped;
  if (item.size > (1u << 20))
    return this->Fail(error, "header.json has " + std::to_string(item.size) +
        " bytes; a .trx header is a few hundred (at most 1 MiB is read)");
  if (!this->Bytes(item, data, inflated, mapped, error))
    return false;
  json::Value header;
  std::string why;
  if (!json::Parse(reinterpret_cast<const char*>(data), item.size, header, why))
    return this->Fail(error, "header.json is not valid JSON: " + why);
  if (header.kind != json::Value::Kind::Object)
    return this->Fail(error, "header.json is not a JSON object");
  auto count = [&](const char* key, std::uint64_t& value) {
    const json::Value* v = header.Find(key);
    if (!v)
      return this->Fail(error, std::string("header.json has no ") + key);
    if (!v->IsInteger() || v->number < 0)
      return this->Fail(error, std::string("header.json ") + key + " is " + json::Write(*v) +
          ", not a non-negative integer (at most 2^53)");
    value = static_cast<std::uint64_t>(v->number);
    return true;
  };
  if (!count("NB_STREAMLINES", this->Streamlines) || !count("NB_VERTICES", this->Vertices))
    return false;
  for (const auto& member : header.members)
  {
    TractHeaderEntry entry;
    entry.key = member.first;
    const json::Value& v = member.second;
    entry.text = v.kind == json::Value::Kind::String ? v.text : json::Write(v);
    // Numbers, flattened in order (VOXEL_TO_RASMM's 16 row-major, DIMENSIONS' 3).
    std::vector<const json::Value*> stack{ &v };
    while (!stack.empty())
    {
      const json::Value* top = stack.back();
      stack.pop_back();
      if (top->IsNumber())
        entry.numbers.push_back(top->number);
      for (auto it = top->items.rbegin(); it != top->items.rend(); ++it)
        stack.push_back(&*it);
    }
    out.header.push_back(std::move(entry));
  }
  return this->ReadReference(header, out, error);
}

bool Loader::ReadReference(const json::Value& header, Tractogram& out, std::string& error)
{
  const json::Value* affine = header.Find("VOXEL_TO_RASMM");
  const json::Value* dims = header.Find("DIMENSIONS");
  if (!affine || !dims)
  {
    this->Warn(std::string("header.json has no ") + (affine ? "DIMENSIONS" : "VOXEL_TO_RASMM") +
      ": the tractogram has no reference grid");
    return true;
  }
  TractReference& ref = out.reference;
  bool ok = affine->items.size() == 4;
  for (std::size_t r = 0; ok && r < 4; ++r)
  {
    const json::Value& row = affine->items[r];
    ok = row.items.size() == 4;
    for (std::size_t c = 0; ok && c < 4; ++c)
    {
      ok = row.items[c].IsNumber();
      ref.voxelToRas[r * 4 + c] = row.items[c].number;
    }
  }
  if (!ok)
    return this->Fail(error, "header.json VOXEL_TO_RASMM is " + json::Write(*affine) +
        ", not a 4x4 array of numbers");
  ok = dims->items.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i)
  {
    ok = dims->items[i].IsInteger() && dims->items[i].number >= 1 &&
      dims->items[i].number <= 2147483647.0;
    ref.dimensions[i] = ok ? static_cast<int>(dims->items[i].number) : 1;
  }
  if (!ok)
    return this->Fail(error, "header.json DIMENSIONS is " + json::Write(*dims) +
        ", not three positive integers");
  // Voxel sizes: the lengths of the affine's columns; orientation letters as nibabel's
  // aff2axcodes gives them for an affine without shear (the largest component of each column).
  const char* letters[3][2] = { { "R", "L" }, { "A", "P" }, { "S", "I" } };
  ref.voxelOrder.clear();
  for (int c = 0; c < 3; ++c)
  {
    double length = 0.0;
    int axis = 0;
    for (int r = 0; r < 3; ++r)
    {
      const double v = ref.voxelToRas[r * 4 + c];
      length += v * v;
      if (std::fabs(v) > std::fabs(ref.voxelToRas[axis * 4 + c]))
        axis = r;
    }
    ref.voxelSize[c] = std::sqrt(length);
    ref.voxelOrder += letters[axis][ref.voxelToRas[axis * 4 + c] < 0 ? 1 : 0];
  }
  ref.valid = true;
  return true;
}

bool Loader::Plan(const Item& item, std::uint64_t tuples, const char* what, Planned& plan,
  std::string& error, const char* rule, bool (*fits)(const Planned&))
{
  const std::size_t slash = item.path.rfind('/');
  const std::string file = slash == std::string::npos ? item.path : item.path.substr(slash + 1);
  std::string dtype, why;
  if (!trx::SplitName(file, plan.name, plan.components, dtype, why))
    return this->Fail(error, item.path + " " + why);
  if (!trx::ParseType(dtype, plan.type))
    return this->Fail(error, item.path + ": unknown dtype '" + dtype +
        "' (expected int8..int64, uint8..uint64, float16, float32, float64 or bit)");
  if (plan.components > 1000000)
    return this->Fail(error, item.path + ": " + std::to_string(plan.components) +
        " components a tuple is beyond any array a .trx holds");
  if (fits && !fits(plan))
    return this->Fail(error, item.path + ": " + rule);
  const std::uint64_t tupleBytes = plan.components * plan.type.fileBytes;
  if (tuples == AnyCount)
    tuples = item.size / tupleBytes;
  if (item.size % tupleBytes != 0 || item.size / tupleBytes != tuples)
    return this->Fail(error, item.path + " holds " + std::to_string(item.size) + " bytes (" +
        std::to_string(item.size / tupleBytes) + " tuples of " + std::to_string(tupleBytes) +
        " bytes), but the header's " + what + " is " + std::to_string(tuples));
  plan.item = &item;
  plan.tuples = tuples;
  return true;
}

bool Loader::Bytes(const Item& item, const unsigned char*& data, Column<unsigned char>& inflated,
  MappedFile& mapped, std::string& error)
{
  if (item.entry)
  {
    if (!zip::Inflate(item.archive, *item.entry, this->Name, inflated, error))
      return false;
    data = inflated.Data();
    return true;
  }
  if (!item.file.empty())
  {
    if (!mapped.Open(item.file, error))
      return false;
    if (mapped.Size() != item.size) // changed since it was listed
      return this->Fail(error, item.path + " changed size while being read");
    data = mapped.Data();
    return true;
  }
  data = item.bytes;
  return true;
}

bool Loader::Load(const Planned& plan, TractArray& out, bool finite, std::string& error)
{
  const Item& item = *plan.item;
  out.name = plan.name;
  out.components = static_cast<int>(plan.components);
  out.type = plan.type.type;
  const unsigned char* data = nullptr;
  Column<unsigned char> inflated;
  MappedFile mapped;
  // Stored bytes of a file go straight from the page cache into the output (pread): one copy,
  // as from a mapping, but without the mapping's pages adding to the resident memory.
  Descriptor file(plan.type.half ? -1 : item.fd);
  if (!plan.type.half && item.fd < 0 && !item.file.empty())
    file.Open(item.file);
  if (file.fd < 0 && !this->Bytes(item, data, inflated, mapped, error))
    return false;
  const std::size_t outBytes =
    static_cast<std::size_t>(plan.type.half ? item.size * 2 : item.size);
  if (inflated.Size() && !plan.type.half)
    out.bytes = std::move(inflated); // already where the output needs it: no copy
  else
  {
    if (!out.bytes.ReserveExactly(outBytes))
      return this->Fail(error, "not enough memory for " + item.path + " (" +
          FormatBytes(static_cast<double>(outBytes)) + ")");
    out.bytes.Resize(outBytes);
  }
  unsigned char* dst = out.bytes.Data();
  for (std::uint64_t at = 0; at < item.size; at += Chunk)
  {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(Chunk, item.size - at));
    unsigned char* to = dst + (plan.type.half ? at * 2 : at);
    if (plan.type.half)
      for (std::size_t i = 0; i < n / 2; ++i)
      {
        std::uint16_t h;
        std::memcpy(&h, data + at + 2 * i, 2);
        const std::uint32_t bits = trx::FloatBitsOfHalf(h);
        std::memcpy(to + 4 * i, &bits, 4);
      }
    else if (file.fd >= 0)
    {
      if (!file.Read(to, n, item.fileOffset + at))
        return this->Fail(error, "cannot read " + item.path + " (" + std::strerror(errno) + ")");
    }
    else if (data != dst)
      std::memcpy(to, data + at, n);
    if (finite && !trx::Finite(to, plan.type.half ? 2 * n : n, SizeOf(out.type)))
      return this->Fail(error, item.path + ": vertex " +
          std::to_string(((plan.type.half ? 2 * at : at) + trx::FirstNonFinite(to, plan.type.half ? 2 * n : n, SizeOf(out.type))) /
            (3 * SizeOf(out.type))) + " has a non-finite coordinate (NaN or Inf)");
    if (!this->Progress(n, error))
      return false;
  }
  return true;
}

bool Loader::LoadOffsets(const Planned& plan, Tractogram& out, std::string& error)
{
  const Item& item = *plan.item;
  const unsigned char* data = nullptr;
  Column<unsigned char> inflated;
  MappedFile mapped;
  if (!this->Bytes(item, data, inflated, mapped, error))
    return false;
  const std::size_t n = static_cast<std::size_t>(plan.tuples);
  const std::size_t N = static_cast<std::size_t>(this->Streamlines);
  if (!out.offsets.ReserveExactly(N + 1))
    return this->Fail(error, "not enough memory for " + std::to_string(N + 1) + " offsets");
  out.offsets.Resize(N + 1);
  std::uint64_t* offsets = out.offsets.Data();
  if (plan.type.type == TractValueType::UInt64 && n > 0) // (an empty file maps to null)
    std::memcpy(offsets, data, n * 8);
  else
    for (std::size_t i = 0; i < n; ++i)
    {
      std::uint32_t v;
      std::memcpy(&v, data + 4 * i, 4);
      offsets[i] = v;
    }
  // N entries are the streamlines' starts (the specification); N + 1 end with NB_VERTICES
  // (trx-python's files). Either way the result is N + 1 offsets ending at NB_VERTICES.
  if (n == N + 1 && offsets[N] != this->Vertices)
    return this->Fail(error, item.path + ": its last entry (" + std::to_string(offsets[N]) +
        ") is not NB_VERTICES (" + std::to_string(this->Vertices) + ")");
  offsets[N] = this->Vertices;
  if (offsets[0] != 0)
    return this->Fail(error, item.path + ": the first streamline starts at vertex " +
        std::to_string(offsets[0]) + ", not 0" +
        (N == 0 ? " (NB_STREAMLINES is 0 but NB_VERTICES is " + std::to_string(this->Vertices) + ")"
                : std::string()));
  for (std::size_t i = 1; i <= N; ++i)
    if (offsets[i] < offsets[i - 1] || offsets[i] > this->Vertices)
      return this->Fail(error, item.path + ": offset " + std::to_string(i) + " (" +
          std::to_string(offsets[i]) + ") " +
          (offsets[i] > this->Vertices ? "is past the end (NB_VERTICES " +
                std::to_string(this->Vertices) + ")"
                                       : "is less than the one before it (" +
                std::to_string(offsets[i - 1]) + "): offsets must not decrease"));
  return this->Progress(item.size, error);
}

bool Loader::LoadGroup(const Planned& plan, Tractogram& out, std::string& error)
{
  const unsigned char* data = nullptr;
  Column<unsigned char> inflated;
  MappedFile mapped;
  if (!this->Bytes(*plan.item, data, inflated, mapped, error))
    return false;
  TractGroup group;
  group.name = plan.name;
  const std::size_t n = static_cast<std::size_t>(plan.tuples);
  if (!group.members.ReserveExactly(n))
    return this->Fail(error, "not enough memory for " + plan.item->path);
  group.members.Resize(n);
  if (n)
    std::memcpy(group.members.Data(), data, n * 4);
  for (std::size_t i = 0; i < n; ++i)
    if (group.members[i] >= this->Streamlines)
      return this->Fail(error, plan.item->path + ": member " + std::to_string(i) +
          " is streamline " + std::to_string(group.members[i]) + ", but there are " +
          std::to_string(this->Streamlines));
  out.groups.push_back(std::move(group));
  return this->Progress(plan.item->size, error);
}

bool Loader::PlanRoot(const Item& item, Plans& plans, std::string& error)
{
  const std::string& p = item.path;
  const bool isPositions = p[0] == 'p';
  Planned& target = isPositions ? plans.positions : plans.offsets;
  if (target.item)
    return this->Fail(error, "two " + std::string(isPositions ? "positions" : "offsets") +
        " entries (" + target.item->path + ", " + p + ")");
  if (isPositions)
    return this->Plan(item, this->Vertices, "NB_VERTICES", target, error,
      "positions must be positions.3.float16, .float32 or .float64",
      [](const Planned& q) { return q.components == 3 && !IsInteger(q.type.type); });
  // N or N + 1 entries: the size decides which.
  const auto isOffsets = [](const Planned& q) {
    return q.components == 1 &&
      (q.type.type == TractValueType::UInt32 || q.type.type == TractValueType::UInt64);
  };
  const std::uint64_t width = p.size() > 6 && p.compare(p.size() - 6, 6, "uint32") == 0 ? 4 : 8;
  const bool withEnd = item.size / width != this->Streamlines;
  return this->Plan(item, this->Streamlines + (withEnd ? 1 : 0),
    withEnd ? "NB_STREAMLINES + 1" : "NB_STREAMLINES", target, error,
    "offsets must be offsets.uint32 or offsets.uint64", isOffsets);
}

bool Loader::PlanAll(const std::vector<Item>& items, const Item* header, Plans& plans,
  std::string& error)
{
  bool warnedDpg = false;
  std::set<std::string> seen;
  for (const Item& item : items)
  {
    const std::string& p = item.path;
    if (!seen.insert(p).second)
      return this->Fail(error, "two entries named " + p);
    const std::size_t slash = p.find('/');
    const std::string folder = slash == std::string::npos ? "" : p.substr(0, slash);
    const bool nested = slash != std::string::npos && p.find('/', slash + 1) != std::string::npos;
    if (&item == header)
      continue;
    if (folder.empty() && (p.rfind("positions.", 0) == 0 || p.rfind("offsets.", 0) == 0))
    {
      if (!this->PlanRoot(item, plans, error))
        return false;
    }
    else if ((folder == "dpv" || folder == "dps" || folder == "groups") && !nested)
    {
      const bool group = folder == "groups";
      Planned plan;
      if (!this->Plan(item, folder == "dpv" ? this->Vertices : group ? AnyCount : this->Streamlines,
            folder == "dpv" ? "NB_VERTICES" : "NB_STREAMLINES", plan, error,
            group ? "a group must be groups/NAME.uint32" : nullptr,
            group ? +[](const Planned& q) {
              return q.components == 1 && q.type.type == TractValueType::UInt32;
            } : nullptr))
        return false;
      (folder == "dpv" ? plans.dpv : folder == "dps" ? plans.dps : plans.groups).push_back(plan);
    }
    else if (folder == "dpg")
    {
      if (!warnedDpg)
        this->Warn("data per group (dpg/) is not read: the plugin has no per-group arrays");
      warnedDpg = true;
    }
    else
      this->Warn("entry " + p + " is not part of the .trx layout; ignored");
  }
  if (!plans.positions.item || !plans.offsets.item)
    return this->Fail(error, std::string("no ") + (plans.positions.item ? "offsets" : "positions") +
        " entry (a .trx needs positions.3.<dtype> and offsets.<uint32|uint64>)");
  return true;
}

bool Loader::Build(const std::vector<Item>& items, Tractogram& out, std::string& error)
{
  out = Tractogram();
  const Item* header = nullptr;
  for (const Item& item : items)
    if (item.path == "header.json")
      header = &item;
  if (!header)
    return this->Fail(error, "no header.json (not a .trx)");
  Plans plans; // every entry's size against the header before anything is allocated
  if (!this->ReadHeader(*header, out, error) || !this->PlanAll(items, header, plans, error))
    return false;
  // What the output will take, against the caller's limit (and the budget).
  double bytes = (this->Streamlines + 1.0) * 8;
  std::uint64_t input = 0;
  for (const std::vector<Planned>* list : { &plans.dpv, &plans.dps, &plans.groups })
    for (const Planned& plan : *list)
      bytes += (plan.type.half ? 2.0 : 1.0) * plan.item->size, input += plan.item->size;
  bytes += (plans.positions.type.half ? 2.0 : 1.0) * plans.positions.item->size;
  this->Total = input + plans.positions.item->size + plans.offsets.item->size;
  if (this->Options.memoryLimit && bytes > this->Options.memoryLimit)
    return this->Fail(error, "the tractogram needs " + FormatBytes(bytes) +
        " of memory, more than the " +
        FormatBytes(static_cast<double>(this->Options.memoryLimit)) + " allowed");
  std::string why;
  if (!FitsMemoryBudget(bytes, this->Name, why))
    return this->Fail(error, why);
  if (!this->LoadOffsets(plans.offsets, out, error) ||
    !this->Load(plans.positions, out.positions, true, error))
    return false;
  out.positions.name = "Points";
  for (const auto& [list, arrays] : { std::make_pair(&plans.dpv, &out.pointData),
         std::make_pair(&plans.dps, &out.cellData) })
    for (const Planned& plan : *list)
    {
      arrays->emplace_back();
      if (!this->Load(plan, arrays->back(), false, error))
        return false;
    }
  for (const Planned& plan : plans.groups)
    if (!this->LoadGroup(plan, out, error))
      return false;
  return true;
}


} // namespace

namespace
{
bool ParseZip(const unsigned char* data, std::size_t size, int fd, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options)
{
  std::vector<zip::Entry> entries;
  if (!zip::ReadDirectory(data, size, name, entries, error))
    return false;
  std::vector<Item> items;
  for (const zip::Entry& entry : entries)
  {
    if (entry.IsDirectory())
      continue;
    Item item;
    item.path = entry.name;
    item.size = entry.size;
    if (entry.method == 0)
    {
      item.bytes = data + entry.dataOffset;
      item.fd = fd;
      item.fileOffset = entry.dataOffset;
    }
    else
    {
      item.archive = data;
      item.entry = &entry;
    }
    items.push_back(std::move(item));
  }
  trx::StripCommonFolder(items);
  Loader loader(name, options);
  return loader.Build(items, out, error);
}

} // namespace

bool ParseTrxZip(const unsigned char* data, std::size_t size, const std::string& name,
  Tractogram& out, std::string& error, const TractReadOptions& options)
{
  return ParseZip(data, size, -1, name, out, error, options);
}

bool ReadTrx(const std::string& path, Tractogram& out, std::string& error,
  const TractReadOptions& options)
{
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
  {
    std::vector<Item> items;
    if (!trx::ListDirectory(path, "", 0, items, error))
      return false;
    Loader loader(path, options);
    return loader.Build(items, out, error);
  }
  // The mapping serves the directory and the small entries; the large stored ones are read
  // with pread on a descriptor of the same file.
  MappedFile file;
  if (!file.Open(path, error))
    return false;
  Descriptor fd(-1);
  fd.Open(path);
  return ParseZip(file.Data(), file.Size(), fd.fd, path, out, error, options);
}
} // namespace dti
