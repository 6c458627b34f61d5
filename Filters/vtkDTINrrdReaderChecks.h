// vtkDTINrrdReaderChecks.h: what vtkDTINrrdReader checks around Teem (private to the reader):
// that the file and its data file are readable files, that a detached data file has the size
// the header claims, and how much memory reading a file takes; and Teem's loading itself, one
// call at a time, with Teem's error text joined into one line.
#pragma once

#include "DTINrrdGeometry.h"

#include <teem/nrrd.h>

#include <string>

namespace dtivtk
{
namespace nrrdio
{
/// Owns a Nrrd (nrrdNuke on destruction: header, data and key/values).
struct NrrdPtr
{
  Nrrd* nrrd = nrrdNew();
  NrrdPtr() = default;
  NrrdPtr(const NrrdPtr&) = delete;
  NrrdPtr& operator=(const NrrdPtr&) = delete;
  ~NrrdPtr() { nrrdNuke(this->nrrd); }
};

/// True when `path` names an existing, readable file (not a directory). Otherwise false, with
/// `error` saying which it is not: "it is a directory, expected a file", "it does not exist",
/// "it is not readable (no read permission)".
bool CheckReadableFile(const std::string& path, std::string& error);

/// Loads `fileName` into `nrrd`: only the header when headerOnly (then also checking that a
/// detached data file is a readable file of the size the header's sizes and type need).
/// Returns false with `error` (Teem's message, or what the checks found) on failure.
bool LoadNrrd(const char* fileName, bool headerOnly, Nrrd* nrrd, std::string& error);

/// Bytes reading the file `nrrd` (a loaded header) into the reader's output takes at its peak:
/// Teem's copy of the samples plus the output arrays for the interpretation `g` (9 or 3
/// values per voxel for tensors and vectors, in double for double files and float otherwise,
/// a Mask for masked tensors; the file's own values for the rest) plus one byte per voxel for
/// the NonFiniteSample flags when `flags`.
double ReadBytes(const Nrrd* nrrd, const dti::nrrd::Interpretation& g, bool flags);
} // namespace nrrdio
} // namespace dtivtk
