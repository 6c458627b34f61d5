// FuzzNrrdReader.cxx: libFuzzer harness of the whole DTI NRRD reader (vtkDTINrrdReader: Teem's
// nrrdLoad, the header checks, the geometry core DTINrrdGeometry, the conversion to VTK arrays).
//
// An input is one NRRD file, or a detached header and its data: when the input holds the
// separator "\0DATA\0", the bytes before it are written to fuzz.nhdr and those after it to the
// file "d" (the corpus headers say "data file: d", raw, gzip, bzip2, ascii or hex); otherwise
// the whole input is fuzz.nrrd. The first byte picks the reader's options. Besides the
// sanitizers, the harness aborts on what the reader must never do: more than one error for one
// file, an output with NaN or Inf values, or an output that is half there (points without
// arrays). Build and run: docs/nrrd-reader.md.
#include "vtkDTINrrdReader.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>

namespace
{
// Counts errors instead of printing them (printing would dominate the run time).
class CountingOutputWindow : public vtkOutputWindow
{
public:
  static CountingOutputWindow* New();
  vtkTypeMacro(CountingOutputWindow, vtkOutputWindow);
  void DisplayText(const char*) override {}
  void DisplayErrorText(const char*) override { ++this->Errors; }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  int Errors = 0;
};
vtkStandardNewMacro(CountingOutputWindow);

CountingOutputWindow* Window()
{
  static CountingOutputWindow* window = [] {
    CountingOutputWindow* w = CountingOutputWindow::New();
    vtkOutputWindow::SetInstance(w);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF); // errors are counted, not printed
    return w;
  }();
  return window;
}

std::string WorkDir()
{
  static const std::string dir = [] {
    char pattern[] = "/tmp/dtinrrd-fuzz-XXXXXX";
    const char* made = mkdtemp(pattern);
    if (!made)
      std::abort();
    return std::string(made);
  }();
  return dir;
}

void Write(const std::string& path, const uint8_t* data, size_t size)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void CheckOutput(vtkImageData* image)
{
  vtkPointData* pd = image->GetPointData();
  if (image->GetNumberOfPoints() > 0 && pd->GetNumberOfArrays() == 0)
  {
    std::fprintf(stderr, "output has points but no arrays\n");
    std::abort();
  }
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = pd->GetArray(a);
    if (!array || array->GetNumberOfTuples() != image->GetNumberOfPoints())
    {
      std::fprintf(stderr, "array %d does not match the points\n", a);
      std::abort();
    }
    const int type = array->GetDataType();
    if (type != VTK_FLOAT && type != VTK_DOUBLE)
      continue;
    const vtkIdType n = array->GetNumberOfValues();
    for (vtkIdType i = 0; i < n; ++i)
    {
      if (!std::isfinite(array->GetComponent(i / array->GetNumberOfComponents(),
            static_cast<int>(i % array->GetNumberOfComponents()))))
      {
        std::fprintf(stderr, "non-finite value in '%s'\n", array->GetName());
        std::abort();
      }
    }
  }
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  if (size < 1)
    return 0;
  const uint8_t options = data[0];
  ++data;
  --size;
  const std::string dir = WorkDir();
  std::remove((dir + "/d").c_str());
  std::string file;
  static const char separator[] = { '\0', 'D', 'A', 'T', 'A', '\0' };
  const uint8_t* split = static_cast<const uint8_t*>(
    memmem(data, size, separator, sizeof(separator)));
  if (split)
  {
    file = dir + "/fuzz.nhdr";
    Write(file, data, static_cast<size_t>(split - data));
    const uint8_t* rest = split + sizeof(separator);
    Write(dir + "/d", rest, static_cast<size_t>(data + size - rest));
  }
  else
  {
    file = dir + "/fuzz.nrrd";
    Write(file, data, size);
  }

  CountingOutputWindow* window = Window();
  window->Errors = 0;
  vtkNew<vtkDTINrrdReader> reader;
  reader->SetFileName(file.c_str());
  reader->SetOutputSpace(options & 1 ? vtkDTINrrdReader::FILE_SPACE : vtkDTINrrdReader::RAS);
  reader->SetApplyMeasurementFrame((options & 2) == 0);
  reader->SetNonFiniteSamples(
    options & 4 ? vtkDTINrrdReader::REPLACE_WITH_ZERO : vtkDTINrrdReader::REJECT_FILE);
  reader->Update();
  if (window->Errors > 1)
  {
    std::fprintf(stderr, "%d errors for one file, expected at most one\n", window->Errors);
    std::abort();
  }
  CheckOutput(reader->GetOutput());
  if (window->Errors == 1 && reader->GetOutput()->GetNumberOfPoints() != 0)
  {
    std::fprintf(stderr, "an error, but the output is not empty\n");
    std::abort();
  }
  return 0;
}
