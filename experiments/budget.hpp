// What the machine has for a run, checked before it starts: a run the memory or the disk
// under its --out cannot hold is refused with the amounts, not found out hours in.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace aspomdp {

// An amount of memory or disk for a message: "564 GiB", "2.25 GiB", "0.577 MiB".
std::string size_text(double bytes);
// Refuses, before it starts, a run whose rows would need more than half this machine's memory:
// InputError "`what` need about X GiB, more than half this machine's memory (Y GiB); `advice`".
void refuse_beyond_memory(double bytes, const std::string& what, const std::string& advice);
// Refuses a run whose `rows` trial rows would not fit on the disk under `out` (at least 100
// bytes a row of trials.csv, written twice: checkpoint and result). `source` labels the error.
void refuse_beyond_disk(const std::string& source, const std::filesystem::path& out, size_t rows);

}  // namespace aspomdp
