// libFuzzer target: the OpenSim Storage reader (io/storage), with and without OpenSim's names of
// the wrist coordinates (a full-body model's with a sign and an offset); a table it accepts and
// whose cells are all numbers is written back in radians and must read back to the same numbers.
#include <cmath>
#include <sstream>

#include "fuzz_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/storage.hpp"

namespace {

void round_trip(const wristlab::CsvTable& t) {
  using namespace wristlab;
  std::ostringstream out;
  try {
    write_storage(out, t, "fuzz-out.sto");
  } catch (const InputError&) {
    return;  // a cell that is not a number: not writable, as documented
  }
  std::istringstream in(out.str());
  const CsvTable back = read_storage(in, "fuzz-out.sto");  // must not throw: it wrote it
  fuzz::require(back.header == t.header && back.rows.size() == t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c = 0; c < t.header.size(); ++c) fuzz::require(back.number(r, c) == t.number(r, c));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wristlab;
  for (int mapping = 0; mapping < 3; ++mapping) {
    std::istringstream in(fuzz::text(data, size));
    StorageReadOptions o;
    o.mapping.opensim_coordinates = mapping > 0;
    if (mapping == 2) {  // a full-body model's right arm, one joint's sign and zero changed
      o.mapping.opensim_model = OpenSimModel::kFullBody;
      o.mapping.side = BodySide::kRight;
      o.mapping.signs.beta = -1;
      o.mapping.offsets_deg.alpha = 45;
    }
    try {
      const CsvTable t = read_storage(in, "fuzz.sto", o);
      fuzz::require(!t.header.empty() && t.header.front() == "time");
      for (std::size_t r = 0; r < t.rows.size(); ++r)
        for (std::size_t c = 0; c < t.header.size(); ++c)
          if (is_angle_column(t.header[c])) fuzz::require(std::isfinite(t.number(r, c)));  // checked on reading
      round_trip(t);
    } catch (const InputError&) {
    }
  }
  return 0;
}
