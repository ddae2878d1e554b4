#pragma once
/// \file execution/journal.hpp
/// Checkpoints of a long study: each finished work item is appended, as one line, to a journal
/// file as soon as it completes, so that a study stopped by Ctrl-C or killed outright can resume
/// without recomputing what was finished. A journal belongs to one config: its first line holds
/// a fingerprint of the config, and a journal with another fingerprint is refused.
///
/// Format (text, one record a line, doubles with 17 significant digits so they round-trip):
///     wristlab-journal 1 <fingerprint>
///     <item index> <prediction fields...>
/// A last line cut short by a kill is ignored on reading.

#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include "wristlab/study/hypothesis.hpp"

namespace wristlab {

/// A 64-bit FNV-1a fingerprint of a text, as 16 hex digits.
std::string fingerprint(const std::string& text);

/// One prediction as a single line of text, and back (exact: doubles round-trip).
std::string serialize_prediction(const Prediction& p);
/// Throws InputError (with `where` in the message) on a malformed line.
Prediction parse_prediction(const std::string& line, const std::string& where);

/// The records of the journal at `path`, by item index, without opening it for writing (a last
/// line cut short is ignored; `whole_bytes`, when given, receives the length of its whole lines).
/// Throws InputError naming the file when it cannot be read, is not a journal or belongs to
/// another config.
std::map<std::size_t, Prediction> read_journal(const std::string& path, const std::string& config_fingerprint,
                                               std::size_t* whole_bytes = nullptr);

/// An append-only journal of finished work items.
class Journal {
 public:
  /// Opens `path` for a config with fingerprint `config_fingerprint`. An existing journal is read
  /// (its records become finished()) when `resume` is true and refused when its fingerprint
  /// differs; without `resume` it is started afresh. Throws InputError naming the file.
  Journal(const std::string& path, const std::string& config_fingerprint, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// Records read from the journal when it was opened, by item index.
  const std::map<std::size_t, Prediction>& finished() const { return finished_; }
  /// Appends one finished item and flushes it to the operating system (thread-safe).
  void record(std::size_t index, const Prediction& p);
  /// Removes the journal file (after the study's outputs are written).
  void remove();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::mutex mutex_;
  std::map<std::size_t, Prediction> finished_;
};

}  // namespace wristlab
