// The pieces of `rcmik compare`'s results.md: the paper's published values
// (data/published/paper_tables.yaml) and the Markdown report built from
// summary.json, so that every measured number in the report is one of
// summary.json's.
#pragma once

#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/figure_script.h"
#include "rcmik/kinematics/types.h"
#include "rcmik/problems/settings.h"

namespace rcmik::cli {

// Table II / III values of one run of the paper (without or with optimisation).
struct PublishedRun {
  std::optional<double> avg_manipulability, max_manipulability, avg_rcm_error_mm, avg_pose_error;
};

struct PublishedScenario {
  std::string table;  // "II" or "III"
  std::string chain;  // "KC-1", "KC-2"
  PublishedRun off, on;
  std::optional<double> avg_manipulability_change_percent;  // as the paper's text states it
  std::string orientation_note;  // rcmik's: why the file's R_d departs from the stated one ("")
  std::string start_note;        // rcmik's: why the file starts from its first point ("")
};

struct PublishedTables {
  std::string source;                                  // the paper and its tables
  Matrix3 orientation;                                 // R_d as the paper states it
  std::map<std::string, Matrix3> orientation_names;    // R_up, R_down (optional key)
  std::string timing;                                  // the paper's timing statement
  std::map<std::string, TaskGains> table_i_gains;      // by chain, in rcmik's form
  std::map<std::string, PublishedScenario> scenarios;  // by rcmik scenario name
};

// Reads paper_tables.yaml; throws InputError naming the file and key.
PublishedTables LoadPublishedTables(const std::string& file);

// What the report needs to know about a scenario besides its runs.
struct ReportScenario {
  std::string name;
  std::string description;
  bool rcm = false;
  // A pose/RCM conflict scenario (IsConflictScenario in compare_command.h):
  // no point can meet both tasks. Not in Tables II/III or the change table;
  // reported in the section "Conflict: strict and weighted priorities".
  bool conflict = false;
  // Distance constraints (scenario key `constraints`, or distance tasks):
  // reported in "Distance constraints", with the constraints in words.
  bool obstacle = false;
  std::vector<std::string> constraints;
  // A moving trocar (rcm.motion): reported in "Moving trocar", with the
  // motion in words. Both kinds are kept out of Tables II/III.
  bool moving_trocar = false;
  std::string motion;
  double rcm_error_max = 0.0;  // m, the scenario's solver.rcm_error_max
  double max_error = 0.0;      // the scenario's solver.max_error (pose)
  // How it departs from the paper, one Markdown sentence each; the report
  // lists a sentence once with every scenario it applies to.
  std::vector<std::string> differences;
};

struct ReportInput {
  nlohmann::ordered_json summary;  // summary.json: {"machine": ..., "runs": [...]}
  std::vector<ReportScenario> scenarios;
  std::vector<std::string> solvers;
  PublishedTables published;
  std::vector<Figure> figures;    // files relative to results.md
  std::string figures_not_drawn;  // why there are no figures ("" if drawn)
  std::string command;            // the command line that produced the report
};

// The label of every published value in the report.
inline constexpr const char* kPublishedLabel = "published (paper), not measured here";

// results.md: Tables II and III beside the published values, the change of
// average manipulability with optimisation (conflict scenarios left out of
// these three), per-run timing and status counts, the conflict section
// (per conflict scenario, solver and setting: points, statuses, average and
// max RCM and pose errors, and what they show), what differs from the paper
// (including the gains of rcmik/problems/settings.h that depart from Table I), and
// the figures.
void WriteResultsMarkdown(const ReportInput& input, std::ostream& out);

// Numbers as the report prints them (4 significant digits; "-" if absent).
std::string FormatNumber(std::optional<double> value);

}  // namespace rcmik::cli
