// vtkDTIMemoryBudget.h: the filters' name for the core's memory budget (DTIMemoryBudget.h:
// MemAvailable, RLIMIT_AS, DTIFIBERS_MEMORY_LIMIT_MB), shared with the representation.
#pragma once

#include "DTIMemoryBudget.h"

namespace dtivtk
{
using dti::FitsMemoryBudget;
using dti::FormatBytes;
using dti::MemoryBudget;
} // namespace dtivtk
