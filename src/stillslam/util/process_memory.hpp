#pragma once
// This process's memory as Linux reports it (/proc/self/status), for benchmarks and run stats.
namespace stillslam {

// Resident set size (VmRSS) in MiB. Throws Error when /proc/self/status has no such line.
[[nodiscard]] double resident_mib();
// Peak resident set size (VmHWM) in MiB since the start or the last reset_peak_resident().
[[nodiscard]] double peak_resident_mib();
// Resets the peak to the current resident size (writes 5 to /proc/self/clear_refs); false when
// the kernel does not allow it.
bool reset_peak_resident();

}  // namespace stillslam
