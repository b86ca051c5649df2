// Files written whole or not at all, in one place for every writer (results, reports,
// checkpoints): a unique temporary name beside the target, the bytes flushed to disk,
// then a rename over the target; on any failure the temporary file is removed.
#pragma once

#include <filesystem>
#include <string>

namespace rayrobust::verify {

// Writes `text` to a new temporary file beside `target` (".<name>.rrtmp-XXXXXX") and
// flushes it to disk; returns its path. Throws std::runtime_error naming `target` (and
// leaves no file) on failure.
std::filesystem::path write_temporary(const std::filesystem::path& target, const std::string& text);
// Renames a temporary file of write_temporary over its target; on failure removes it and
// throws std::runtime_error naming the target.
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& target);
// Both: `target` is replaced by `text` whole, or left as it was.
void write_file_atomically(const std::filesystem::path& target, const std::string& text);
// Whether `p` is what a writer killed between write_temporary and commit_temporary left
// (or the fixed ".tmp" names of rayrobust before temporary names were unique).
bool is_temporary_leftover(const std::filesystem::path& p);

}  // namespace rayrobust::verify
