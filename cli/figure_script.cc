#include "cli/figure_script.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace rcmik::cli {
namespace fs = std::filesystem;

namespace {

std::string LastLine(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

}  // namespace

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::string(value) : fallback;
}

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

DrawnFigures DrawFigures(const FigureScript& s, bool requested, const std::string& out,
                         const std::vector<std::string>& arguments, const std::string& command,
                         std::ostream& progress) {
  const std::string python =
      s.python.empty() ? EnvOr("RCMIK_PYTHON", "/usr/bin/python3") : s.python;
  const std::string script =
      s.script.empty() ? EnvOr(s.script_variable.c_str(), s.default_script) : s.script;
  const fs::path dir = fs::path(out) / "figures";
  std::error_code error;
  fs::create_directories(dir, error);
  fs::remove(dir / "figures.json", error);
  DrawnFigures drawn;
  if (!requested) {
    drawn.not_drawn = "not requested (--no-figures).";
    return drawn;
  }
  if (access(python.c_str(), X_OK) != 0) {
    drawn.not_drawn = python + " was not found (set RCMIK_PYTHON).";
  } else if (!fs::exists(script)) {
    drawn.not_drawn =
        "the figure script " + script + " was not found (set " + s.script_variable + ").";
  } else {
    progress << "rcmik " << command << ": drawing figures with " << script << "\n";
    const std::string log = (dir / "plot.log").string();
    std::string line = ShellQuote(python) + " " + ShellQuote(script) + " " + ShellQuote(out);
    for (const std::string& argument : arguments) line += " " + ShellQuote(argument);
    const int status = std::system((line + " >" + ShellQuote(log) + " 2>&1").c_str());
    const fs::path index = dir / "figures.json";
    if (status != 0 || !fs::exists(index)) {
      drawn.not_drawn = script + " failed (" + LastLine(log) + "; log: " + log + ").";
    } else {
      std::ifstream in(index);
      for (const nlohmann::json& figure : nlohmann::json::parse(in)) {
        drawn.figures.push_back({"figures/" + figure.at("file").get<std::string>(),
                                 figure.at("caption").get<std::string>()});
      }
    }
  }
  if (!drawn.not_drawn.empty()) {
    progress << "rcmik " << command << ": warning: figures were not drawn: " << drawn.not_drawn
             << "\n";
  }
  return drawn;
}

}  // namespace rcmik::cli
