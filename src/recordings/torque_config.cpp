#include "wristlab/recordings/torque_config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wristlab/common/error.hpp"
#include "wristlab/io/parameter_file.hpp"
#include "wristlab/io/options_toml.hpp"
#include "wristlab/io/toml.hpp"
#include "wristlab/io/toml_options.hpp"
#include "wristlab/study/study_header.hpp"

namespace wristlab {
namespace fs = std::filesystem;
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open config");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}


// The files of a folder that are recordings: CSV and OpenSim Storage files.
bool is_recording_file(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".csv" || ext == ".sto" || ext == ".mot" || ext == ".mat";
}

std::vector<std::string> recordings_from_node(const toml::node& n, const std::string& where,
                                              const fs::path& base) {
  std::vector<std::string> items;
  if (auto s = n.value<std::string>()) {
    items.push_back(*s);
  } else if (auto a = n.as_array()) {
    for (const toml::node& e : *a) {
      auto s2 = e.value<std::string>();
      if (!s2) throw InputError(where + " must be a file, a folder or a list of files");
      items.push_back(*s2);
    }
  } else {
    throw InputError(where + " must be a file, a folder or a list of files");
  }
  std::vector<std::string> out;
  for (const std::string& item : items) {
    const std::string path = resolve_config_path(item, base.string());
    if (fs::is_directory(path)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::directory_iterator(path))
        if (entry.is_regular_file() && is_recording_file(entry.path()))
          found.push_back(entry.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) throw InputError(where + ": folder '" + item + "' holds no .csv, .sto, .mot or .mat file");
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(path)) {
      out.push_back(path);
    } else {
      throw InputError(where + ": no such file or folder '" + item + "'");
    }
  }
  return out;
}

}

TorqueStudyConfig load_torque_study(const std::string& path) {
  return parse_torque_study(read_text(path), path, fs::path(path).parent_path().string());
}

TorqueStudyConfig torque_study_of_recording(const std::string& recording, const std::string& params,
                                            const RecordingOptions& options) {
  TorqueStudyConfig c;
  c.header.name = fs::path(recording).stem().string();
  c.output_dir = (fs::path("results") / c.header.name).string();
  c.source = recording;
  // How the file is read (unit, mapping, resampling) is the resolved config's [recordings].
  c.text = "# wristlab analyze-torques --recording " + recording + " --params " + params + "\n";
  c.recording = options;
  SubjectSpec s;
  s.name = "subject";
  s.parameters = resolve_parameters(params);
  s.parameters_source = params;
  s.recordings = {recording};
  c.subjects.push_back(s);
  return c;
}

TorqueStudyConfig parse_torque_study(const std::string& text, const std::string& path,
                                     const std::string& base_dir) {
  return parse_torque_study(parse_toml(text, path), text, path, base_dir);
}

TorqueStudyConfig parse_torque_study(const toml::table& root, const std::string& text, const std::string& path,
                                     const std::string& base_dir) {
  TorqueStudyConfig c;
  c.source = path;
  c.text = text;
  const fs::path base(base_dir);
  TomlOptions top(&root, path, "");
  if (top.has("protocol"))
    throw InputError(top.where("protocol") + ": the synthetic protocol is the table [synthetic] (its keys "
                     "unchanged, format included)");

  const StudyStart start = read_study_start(top, base_dir);
  c.header = start.header;
  c.output_dir = start.output_dir;
  c.html = start.html;
  c.signal = read_options<SignalOptions>(top.table("signal"), path, "signal");
  c.recording = read_options<RecordingOptions>(top.table("recordings"), path, "recordings");
  c.synthetic = top.has("synthetic");
  if (c.synthetic) {
    const auto s = read_options<TorqueSyntheticOptions>(top.table("synthetic"), path, "synthetic");
    c.protocol = s.protocol;
    c.synthetic_format = s.format;
  }

  const toml::node* subjects = top.node("subjects");
  if (!subjects) throw InputError(path + ": needs at least one [[subjects]] entry");
  const toml::array* arr = subjects->as_array();
  if (!arr || arr->empty())
    throw InputError(toml_location(path, *subjects) + ": key 'subjects' must be an array of tables");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const std::string key = "subjects[" + std::to_string(i) + "]";
    const toml::table* t = (*arr)[i].as_table();
    if (!t) throw InputError(toml_location(path, (*arr)[i]) + ": '" + key + "' must be a table");
    TomlOptions so(t, path, key);
    SubjectSpec s;
    s.name = so.unique_name("name", [&c](const std::string& n) {
      return std::any_of(c.subjects.begin(), c.subjects.end(), [&n](const SubjectSpec& o) { return o.name == n; });
    });
    s.sex = so.string("sex", "", {"", "male", "female"});
    const ConfiguredParameters cp =
        parameters_from_node(so.node("parameters"), path, so.full_key("parameters"), base.string());
    s.parameters = cp.parameters;
    s.parameters_source = cp.description;
    const toml::node* rn = so.node("recordings");
    if (c.synthetic && rn)
      throw InputError(so.where("recordings") + ": not allowed with [synthetic] (recordings are synthesized)");
    if (!c.synthetic) {
      if (!rn) throw InputError(so.where("recordings") + " is required without [synthetic]");
      s.recordings = recordings_from_node(*rn, so.where("recordings"), base);
    }
    so.finish();
    c.subjects.push_back(std::move(s));
  }
  top.finish();
  return c;
}

std::string TorqueStudyConfig::resolved_toml() const {
  toml::table out = study_start_table(header, output_dir, html);
  out.insert("signal", options_table(signal));
  out.insert("recordings", options_table(recording));
  if (synthetic) out.insert("synthetic", options_table(TorqueSyntheticOptions{protocol, synthetic_format}));
  toml::array subject_tables;
  for (const SubjectSpec& s : subjects) {
    toml::table t{{"name", s.name}, {"sex", s.sex}, {"parameters", parameters_table(s.parameters)}};
    if (!synthetic) {
      toml::array files;
      for (const std::string& f : s.recordings) files.push_back(fs::absolute(f).lexically_normal().string());
      t.insert("recordings", std::move(files));
    }
    subject_tables.push_back(std::move(t));
  }
  out.insert("subjects", std::move(subject_tables));
  std::ostringstream os;
  os << "# Resolved config of torque study '" << header.name << "': every value used, defaults included, paths\n"
     << "# absolute, each subject's parameters written out. `wristlab analyze-torques` on this file\n"
     << "# reproduces the analysis.\n"
     << out << '\n';
  return os.str();
}

}  // namespace wristlab
