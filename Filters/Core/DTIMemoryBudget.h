// DTIMemoryBudget.h: how much memory one filter execution (or the shadow map) may ask for, in
// one place (VTK-free, so that the representation shares it), so that
// a request that cannot fit ends in a clear error instead of std::bad_alloc (which, thrown in a
// vtkSMPTools worker or out of RequestData, aborts ParaView and loses the user's work).
//
// The budget is the smallest of: the memory the kernel reports available (MemAvailable in
// /proc/meminfo), and the room left under the process's address-space limit (RLIMIT_AS, as
// set by `ulimit -v` or a batch scheduler), each scaled by 0.8 for what else the process needs.
// The environment variable DTIFIBERS_MEMORY_LIMIT_MB overrides it (a number of MiB; 0 or an
// unparsable value is ignored), for machines where MemAvailable misleads (containers) or for
// users who want a tighter bound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace dti
{
/// Bytes a filter may allocate now (see the file comment). Never 0: at least 64 MiB.
std::uint64_t MemoryBudget();

/// True when `bytes` fits the budget; otherwise false, with `why` saying what was asked for,
/// what the budget is, and how to raise it ("<what> needs 3.2 GiB but 1.1 GiB is available
/// ...").
bool FitsMemoryBudget(double bytes, const std::string& what, std::string& why);

/// "1.5 GiB", "12.0 MiB", "512 bytes".
std::string FormatBytes(double bytes);
} // namespace dti
