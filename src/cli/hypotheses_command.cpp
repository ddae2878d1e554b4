// wristlab hypotheses: the registered hypotheses, one per line (name and description).
#include <algorithm>
#include <iostream>

#include "commands.hpp"
#include "wristlab/study/hypothesis.hpp"

namespace wristlab::cli {

void add_hypotheses_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("hypotheses", "List the registered redundancy hypotheses (Chapter 3)");
  sub->callback([] {
    const std::vector<HypothesisInfo> all = registered_hypotheses();
    std::size_t width = 0;
    for (const HypothesisInfo& h : all) width = std::max(width, h.name.size());
    for (const HypothesisInfo& h : all)
      std::cout << h.name << std::string(width + 2 - h.name.size(), ' ') << h.description << '\n';
    if (all.empty()) std::cerr << "hypotheses: none registered\n";
  });
}

}  // namespace wristlab::cli
