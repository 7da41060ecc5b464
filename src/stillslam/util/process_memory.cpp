#include "stillslam/util/process_memory.hpp"

#include <fstream>
#include <limits>
#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// The value of `key` (in kB) in /proc/self/status, in MiB.
double status_mib(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string name;
  while (status >> name) {
    if (name == key) {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  throw Error("/proc/self/status", "has no " + key + " line (not Linux?)");
}

}  // namespace

double resident_mib() {
  return status_mib("VmRSS:");
}

double peak_resident_mib() {
  return status_mib("VmHWM:");
}

bool reset_peak_resident() {
  std::ofstream clear_refs("/proc/self/clear_refs");
  clear_refs << "5";
  clear_refs.flush();
  return static_cast<bool>(clear_refs);
}

}  // namespace stillslam
