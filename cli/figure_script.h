// The figures of `rcmik compare` and `rcmik suite`: a Python script
// (tools/plot_results.py, tools/plot_suite.py) run on the output directory.
// It writes OUT/figures/*.png and OUT/figures/figures.json, a list of
// {"file", "caption"}. A missing interpreter or script, or a failing script,
// is not an error of the run: the report says why there are no figures.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace rcmik::cli {

struct Figure {
  std::string file;  // relative to the report (figures/NAME.png)
  std::string caption;
};

struct FigureScript {
  std::string python;           // "": $RCMIK_PYTHON, else /usr/bin/python3
  std::string script;           // "": $<script_variable>, else default_script
  std::string script_variable;  // e.g. RCMIK_PLOT_SCRIPT
  std::string default_script;
};

struct DrawnFigures {
  std::vector<Figure> figures;
  std::string not_drawn;  // why there are no figures ("" if drawn)
};

// Runs `python script OUT arguments...` (each argument shell-quoted here),
// logging to OUT/figures/plot.log. With `requested` false draws nothing
// ("not requested (--no-figures)."). `command` names the subcommand in the
// progress lines.
DrawnFigures DrawFigures(const FigureScript& script, bool requested, const std::string& out,
                         const std::vector<std::string>& arguments, const std::string& command,
                         std::ostream& progress);

// The value of the environment variable `name`, or `fallback` if unset or empty.
std::string EnvOr(const char* name, const std::string& fallback);

// `text` quoted for /bin/sh.
std::string ShellQuote(const std::string& text);

}  // namespace rcmik::cli
