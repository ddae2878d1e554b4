#pragma once
/// \file study/study_header.hpp
/// What every study config starts with, read by one reader: the redundancy study (`wristlab
/// run`), the torque analysis and the pointing analysis share the name rule, the `threads`
/// limit and the output folder's key, and write the same outputs (config.toml resolved,
/// summary.json, report.md):
///
///     study = "thesis-chapter3"     # required: letters, digits, '.', '_', '-'
///     description = "..."
///     threads = 0                   # 0: all cores
///     [output]
///     folder = "../results/x"       # relative to the config; default results/<study>

#include <string>

#include "wristlab/common/options.hpp"
#include "wristlab/io/toml_options.hpp"

namespace wristlab {

/// The largest `threads` a config may ask for (a guard against typos).
inline constexpr int kMaxThreads = 1024;

/// The top-level keys of every study config.
struct StudyHeader {
  std::string name;         ///< `study`: names the output folder
  std::string description;
  int threads = 0;          ///< worker threads; 0: all cores

  template <class Fields>
  void fields(Fields& f) {
    f("study", name, "the study's name (letters, digits, '.', '_', '-'): names the output folder");
    f("description", description, "one line for the report");
    f("threads", threads, Range{0, kMaxThreads}, "", "worker threads (0: all cores); --threads overrides it");
  }
  std::string validate() const;
};

/// The [output] table of the torque and the pointing analyses (the redundancy study adds keys).
struct OutputFolder {
  std::string folder;  ///< "": results/<study> relative to the working directory
  bool html = true;    ///< also write report.html (io/html_report.hpp)

  template <class Fields>
  void fields(Fields& f) {
    f.path("folder", folder, "where the outputs go (default results/<study>)");
    f("html", html, "also write report.html: report.md as one self-contained page with figures and sortable tables");
  }
};

/// A study name: letters, digits, '.', '_', '-' (it names the output folder), not "." or "..".
bool is_valid_study_name(const std::string& name);

/// Reads the header's keys from the top table (`study` is required) and refuses the spellings
/// of earlier versions with the new one: `[study] name = ...` and `output = "folder"`.
StudyHeader read_study_header(TomlOptions& top);

/// The output folder: `folder` when given, else results/<name>.
std::string output_folder(const OutputFolder& output, const std::string& name);

/// The header and the output folder of a torque or a pointing config (whose [output] is
/// OutputFolder; the redundancy study's has more keys).
struct StudyStart {
  StudyHeader header;
  std::string output_dir;
  bool html = true;  ///< [output] html
};
/// read_study_header(), then [output] (paths relative to `base_dir`).
StudyStart read_study_start(TomlOptions& top, const std::string& base_dir);
/// The resolved config's start: the header's keys and [output] folder and html.
toml::table study_start_table(const StudyHeader& header, const std::string& output_dir, bool html = true);

}  // namespace wristlab
