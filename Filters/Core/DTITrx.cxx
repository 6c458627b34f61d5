// Placeholder until the .trx parser lands (being written now): fails with a clear error.
#include "DTITractogram.h"

namespace dti
{
bool ReadTrx(const std::string& path, Tractogram&, std::string& error, const TractReadOptions&)
{
  error = path + ": .trx is not supported yet";
  return false;
}
bool ParseTrxZip(const unsigned char*, std::size_t, const std::string& name, Tractogram&,
  std::string& error, const TractReadOptions&)
{
  error = name + ": .trx is not supported yet";
  return false;
}
bool WriteTrx(const std::string& path, const Tractogram&, std::string& error,
  const TractWriteOptions&)
{
  error = path + ": .trx is not supported yet";
  return false;
}
} // namespace dti
