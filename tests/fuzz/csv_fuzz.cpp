// libFuzzer target: the CSV reader (io/csv) and its number parsing on every cell.
#include <cmath>
#include <sstream>

#include "fuzz_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wristlab;
  std::istringstream in(fuzz::text(data, size));
  try {
    const CsvTable t = read_csv(in, "fuzz.csv");
    fuzz::require(!t.header.empty() && t.rows.size() == t.line_numbers.size());
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      fuzz::require(t.rows[r].size() == t.header.size());
      for (std::size_t c = 0; c < t.header.size(); ++c) {
        fuzz::require(t.find_column(t.header[c]) == c);
        try {
          fuzz::require(std::isfinite(t.number(r, c)));
        } catch (const InputError&) {
        }
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}
