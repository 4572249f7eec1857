#include "experiments/budget.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "core/base/input_error.hpp"

namespace aspomdp {

// Three significant digits in the largest unit that keeps a whole part ("564 GiB", "2.25 GiB",
// "0.577 MiB"): a small amount is not "0.0 GiB".
std::string size_text(double bytes) {
  char text[48];
  if (bytes >= 1099511627776.0) {
    std::snprintf(text, sizeof text, "%.3g TiB", bytes / 1099511627776.0);
  } else if (bytes >= 1073741824.0) {
    std::snprintf(text, sizeof text, "%.3g GiB", bytes / 1073741824.0);
  } else {
    std::snprintf(text, sizeof text, "%.3g MiB", std::max(bytes, 0.0) / 1048576.0);
  }
  return text;
}

void refuse_beyond_memory(double bytes, const std::string& what, const std::string& advice) {
  const double memory = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
                        static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > memory / 2) {
    throw InputError(what + " about " + size_text(bytes) +
                     ", more than half this machine's memory (" + size_text(memory) + "); " +
                     advice);
  }
}

// Rows stream to disk, so memory no longer bounds a run; the disk does. A row takes at least
// 100 bytes of trials.csv (the smoke run's take 102) and is written twice (checkpoint, result).
void refuse_beyond_disk(const std::string& source, const std::filesystem::path& out, size_t rows) {
  struct statvfs disk {};
  if (::statvfs(out.c_str(), &disk) != 0) return;
  const double free = static_cast<double>(disk.f_bavail) * static_cast<double>(disk.f_frsize);
  const double need = 2.0 * 100.0 * static_cast<double>(rows);
  if (need > free) {
    throw InputError(source + ": " + std::to_string(rows) + " trial rows need at least " +
                     size_text(need) + " of disk (trials.csv and its checkpoint), more than the " +
                     size_text(free) + " free under " + out.string() +
                     "; use fewer trials or points, or shards on several disks");
  }
}

}  // namespace aspomdp
