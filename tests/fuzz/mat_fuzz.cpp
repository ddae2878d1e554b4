// libFuzzer target: the .mat reader (io/mat_file). The input is decoded into MATLAB variables
// (vectors and matrices of several classes and lengths, structs of them, text, complex,
// logical and 3-D arrays, any element values including NaN and infinity, repeated names),
// written with matio as a v5 or a v7.3 file, and read back: the reader must refuse with an
// InputError or return a table whose cells are finite numbers in rows of the header's width,
// under distinct names, `time` first when there is one; a table of vectors only is written by
// write_mat_file() and must read back to the same cells. matio's own parser of damaged files is
// Debian's library, not fuzzed here: the files are well formed, the contents anything.
#include <matio.h>
#include <unistd.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "wristlab/common/error.hpp"
#include "wristlab/io/mat_file.hpp"

namespace {

// The bytes as a stream of small decisions.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  std::uint8_t next() { return at < size ? data[at++] : 0; }
  double value() {
    const std::uint8_t kind = next();
    if (kind < 8) {  // raw bits: NaN, infinities, denormals
      std::uint64_t bits = 0;
      for (int i = 0; i < 8; ++i) bits = bits << 8 | next();
      double v = 0.0;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    return static_cast<double>(static_cast<std::int8_t>(next())) / 8.0;
  }
  bool done() const { return at >= size; }
};

constexpr const char* kNames[] = {"time", "alpha", "beta", "gamma", "alpha_dot", "data", "x", "rec"};

// Storage for the data the variables point at (matio is told not to copy it).
struct Store {
  std::vector<std::unique_ptr<std::vector<double>>> doubles;
  std::vector<std::unique_ptr<std::vector<float>>> floats;
  std::vector<std::unique_ptr<std::vector<std::int32_t>>> ints;
  std::vector<std::unique_ptr<std::vector<std::uint8_t>>> bytes;
  std::vector<std::unique_ptr<mat_complex_split_t>> complexes;
};

matvar_t* numeric(Bytes& b, Store& s, const char* name, bool allow_struct);

matvar_t* make_struct(Bytes& b, Store& s, const char* name) {
  const unsigned count = 1 + b.next() % 4;
  std::vector<const char*> fields;
  for (unsigned i = 0; i < count; ++i) fields.push_back(kNames[b.next() % 5]);
  // matio needs distinct field names.
  std::vector<const char*> unique;
  for (const char* f : fields) {
    bool seen = false;
    for (const char* u : unique) seen = seen || std::strcmp(u, f) == 0;
    if (!seen) unique.push_back(f);
  }
  std::size_t dims[2] = {1, 1u + (b.next() % 8 == 0)};  // now and then a struct array
  matvar_t* st = Mat_VarCreateStruct(name, 2, dims, unique.data(), static_cast<unsigned>(unique.size()));
  if (!st) return nullptr;
  for (std::size_t k = 0; k < dims[1]; ++k)
    for (const char* f : unique)
      if (matvar_t* field = numeric(b, s, f, false)) Mat_VarSetStructFieldByName(st, f, k, field);
  return st;
}

matvar_t* numeric(Bytes& b, Store& s, const char* name, bool allow_struct) {
  const std::uint8_t kind = b.next() % (allow_struct ? 9 : 8);
  std::size_t rows = b.next() % 24, cols = 1 + (b.next() % 8 == 0 ? b.next() % 4 : 0);
  if (b.next() % 4 == 0) std::swap(rows, cols);  // a row vector
  std::size_t dims[3] = {rows, cols, 2};
  const std::size_t n = rows * cols * (kind == 6 ? 2 : 1);
  switch (kind) {
    case 0: case 1: case 6: {  // double (kind 6: a 3-D array)
      auto& v = *s.doubles.emplace_back(std::make_unique<std::vector<double>>(n));
      for (double& x : v) x = b.value();
      return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, kind == 6 ? 3 : 2, dims, v.data(), MAT_F_DONT_COPY_DATA);
    }
    case 2: {
      auto& v = *s.floats.emplace_back(std::make_unique<std::vector<float>>(n));
      for (float& x : v) x = static_cast<float>(b.value());
      return Mat_VarCreate(name, MAT_C_SINGLE, MAT_T_SINGLE, 2, dims, v.data(), MAT_F_DONT_COPY_DATA);
    }
    case 3: {
      auto& v = *s.ints.emplace_back(std::make_unique<std::vector<std::int32_t>>(n));
      for (std::int32_t& x : v) x = static_cast<std::int8_t>(b.next());
      return Mat_VarCreate(name, MAT_C_INT32, MAT_T_INT32, 2, dims, v.data(), MAT_F_DONT_COPY_DATA);
    }
    case 4: {  // text
      auto& v = *s.bytes.emplace_back(std::make_unique<std::vector<std::uint8_t>>(n, 'a'));
      return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, v.data(), MAT_F_DONT_COPY_DATA);
    }
    case 5: {  // logical
      auto& v = *s.bytes.emplace_back(std::make_unique<std::vector<std::uint8_t>>(n, 1));
      return Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims, v.data(), MAT_F_DONT_COPY_DATA | MAT_F_LOGICAL);
    }
    case 7: {  // complex
      auto& re = *s.doubles.emplace_back(std::make_unique<std::vector<double>>(n, 1.0));
      auto& im = *s.doubles.emplace_back(std::make_unique<std::vector<double>>(n, 2.0));
      auto& z = *s.complexes.emplace_back(std::make_unique<mat_complex_split_t>());
      z.Re = re.data();
      z.Im = im.data();
      return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_DONT_COPY_DATA | MAT_F_COMPLEX);
    }
    default:
      return make_struct(b, s, name);
  }
}

void check_table(const wristlab::CsvTable& t) {
  using wristlab::fuzz::require;
  require(!t.header.empty() && t.rows.size() == t.line_numbers.size());
  for (std::size_t a = 0; a < t.header.size(); ++a)
    for (std::size_t b = a + 1; b < t.header.size(); ++b) require(t.header[a] != t.header[b]);
  for (std::size_t c = 1; c < t.header.size(); ++c) require(t.header[c] != "time");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    require(t.rows[r].size() == t.header.size());
    for (const std::string& cell : t.rows[r]) {
      double v = 0.0;
      require(wristlab::parse_number(cell, v));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wristlab;
  static const std::string file = "/tmp/wristlab-mat-fuzz-" + std::to_string(getpid()) + ".mat";
  static const std::string back = "/tmp/wristlab-mat-fuzz-" + std::to_string(getpid()) + "-back.mat";
  Bytes b{data, size};
  const bool v73 = b.next() % 4 == 0;
  Store store;
  {
    mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
    if (!mat) return 0;
    for (int count = 0; count < 6 && !b.done(); ++count) {
      matvar_t* v = numeric(b, store, kNames[b.next() % 8], true);
      if (!v) continue;
      Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE);  // a repeated name: matio's business
      Mat_VarFree(v);
    }
    Mat_Close(mat);
  }
  try {
    const CsvTable t = read_mat_file(file);
    check_table(t);
    bool plain = true;
    for (const std::string& name : t.header) plain = plain && name.find('(') == std::string::npos;
    if (plain) {
      write_mat_file(back, t);  // must not throw: every cell is a finite number under a MATLAB name
      const CsvTable again = read_mat_file(back);
      fuzz::require(again.header == t.header && again.rows == t.rows);
    }
  } catch (const InputError&) {
  }
  return 0;
}
