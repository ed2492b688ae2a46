// RINEX observation reader: the public entry points of rinex_obs.h and the verdict on damage.
// The reader itself is the ObsReader of rinex_obs_parser.h (overview there); its header
// records are read in rinex_obs_header.cpp, its layouts built in rinex_obs_layout.cpp and its
// data records in rinex_obs_epochs.cpp.
#include <fstream>

#include <fmt/format.h>

#include "gnss/rinex_obs_parser.h"

namespace canyon::gnss {
namespace obs {

ObsData ObsReader::read() {
  readHeader();
  readData();
  if (v2_) v2HeaderTypes();
  const std::size_t total = damaged_ + data_.epochs.size();
  if (damaged_ > 0 && (data_.epochs.empty() ||
                       (damaged_ >= kMinDamagedForError &&
                        static_cast<double>(damaged_) > kMaxDamagedShare * static_cast<double>(total))))
    throw InputError(name_, first_damage_line_,
                     fmt::format("{} of {} epochs damaged, more than can be trusted; first: {}", damaged_,
                                 total, first_damage_));
  return std::move(data_);
}

}  // namespace obs

ObsData readRinexObs(std::istream& in, const std::string& name, Diagnostics& diag) {
  return obs::ObsReader(in, name, diag).read();
}

ObsData readRinexObs(const std::string& path, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  return readRinexObs(in, path, diag);
}

}  // namespace canyon::gnss
