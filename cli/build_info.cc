#include "cli/build_info.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <thread>

#include "cli/build_info_config.h"

namespace rcmik::cli {
namespace {

// The value of the first line "key<sep>value" of a text file ("" if none),
// without quotes: /proc/cpuinfo ("model name\t: ...") and /etc/os-release.
std::string FirstValue(const std::string& file, const std::string& key, char separator) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0) continue;
    const std::size_t at = line.find(separator, key.size());
    if (at == std::string::npos) continue;
    std::string value = line.substr(at + 1);
    const std::size_t first = value.find_first_not_of(" \t\"");
    const std::size_t last = value.find_last_not_of(" \t\"");
    return first == std::string::npos ? "" : value.substr(first, last - first + 1);
  }
  return "";
}

}  // namespace

nlohmann::ordered_json MachineJson() {
  nlohmann::ordered_json j;
  char host[256] = {};
  j["host"] = gethostname(host, sizeof(host) - 1) == 0 ? std::string(host) : std::string();
  j["cpu"] = FirstValue("/proc/cpuinfo", "model name", ':');
  j["cores"] = std::thread::hardware_concurrency();
  utsname uts{};
  const std::string kernel =
      uname(&uts) == 0 ? std::string(uts.sysname) + " " + uts.release + " " + uts.machine : "";
  j["os"] = FirstValue("/etc/os-release", "PRETTY_NAME", '=');
  j["kernel"] = kernel;
  j["compiler"] = RCMIK_BUILD_COMPILER;
  j["build_type"] = RCMIK_BUILD_TYPE;
  j["flags"] = RCMIK_BUILD_FLAGS;
  j["sanitize"] = std::string(RCMIK_BUILD_SANITIZE) == "ON";
  j["rcmik"] = RCMIK_VERSION;
  j["libraries"] = {{"eigen", RCMIK_VERSION_EIGEN},     {"ceres", RCMIK_VERSION_CERES},
                    {"nlopt", RCMIK_VERSION_NLOPT},     {"ipopt", RCMIK_VERSION_IPOPT},
                    {"urdfdom", RCMIK_VERSION_URDFDOM}, {"yaml-cpp", RCMIK_VERSION_YAML_CPP}};
  return j;
}

}  // namespace rcmik::cli
