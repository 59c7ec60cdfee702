// DIR/suite.md of `rcmik suite`: success rates, fully tracked cases,
// manipulability and its change with optimisation, errors on the conflict
// family, solve-time percentiles, statuses and the figures.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/figure_script.h"

namespace rcmik::suite {

struct SuiteReport {
  const nlohmann::ordered_json* document = nullptr;  // suite.json's content
  // The same cases with every run's per-point solve times ("times_us").
  const std::vector<nlohmann::ordered_json>* cases_with_times = nullptr;
  std::vector<cli::Figure> figures;
  std::string figures_not_drawn;  // why there are no figures ("" if drawn)
};

void WriteSuiteMarkdown(const SuiteReport& report, std::ostream& out);

}  // namespace rcmik::suite
