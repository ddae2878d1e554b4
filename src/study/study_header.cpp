#include "wristlab/study/study_header.hpp"

#include <algorithm>
#include <filesystem>

#include "wristlab/common/error.hpp"
#include "wristlab/io/options_toml.hpp"

namespace wristlab {

bool is_valid_study_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '-';
  });
}

std::string StudyHeader::validate() const {
  if (!is_valid_study_name(name))
    return "study = \"" + name + "\" must be a name of letters, digits, '.', '_' or '-'";
  return "";
}

StudyHeader read_study_header(TomlOptions& top) {
  if (const toml::node* s = top.node("study"); s && s->is_table())
    throw InputError(top.where("study") + ": the study's name and threads are top-level keys: write "
                     "study = \"<name>\" and threads = N instead of [study] name = ..., threads = ...");
  if (const toml::node* o = top.node("output"); o && o->is_string())
    throw InputError(top.where("output") + ": the output folder is a key of the [output] table: write "
                     "[output] folder = \"" + o->as_string()->get() + "\"");
  if (!top.has("study")) throw InputError(top.location() + ": missing key 'study' (the study's name)");
  StudyHeader h;
  OptionReader reader(top, "");
  h.fields(reader);
  if (!is_valid_study_name(h.name))
    throw InputError(top.where("study") + " must be a name of letters, digits, '.', '_' or '-'");
  return h;
}

std::string output_folder(const OutputFolder& output, const std::string& name) {
  return output.folder.empty() ? (std::filesystem::path("results") / name).string() : output.folder;
}

StudyStart read_study_start(TomlOptions& top, const std::string& base_dir) {
  StudyStart s;
  s.header = read_study_header(top);
  const auto output = read_options<OutputFolder>(top.table("output"), top.source(), "output", base_dir);
  s.output_dir = output_folder(output, s.header.name);
  s.html = output.html;
  return s;
}

toml::table study_start_table(const StudyHeader& header, const std::string& output_dir, bool html) {
  toml::table out = options_table(header);
  OutputFolder folder;
  folder.folder = output_dir;
  folder.html = html;
  out.insert("output", options_table(folder));
  return out;
}

}  // namespace wristlab
