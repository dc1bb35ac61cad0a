// Write-then-rename: every output file of the project is written to a temporary
// file in the target folder and renamed into place only when complete, so an
// interrupted or failing tool never leaves a truncated output behind.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace shearagg {

// Calls write(tmp_path) with a unique temporary path in the folder of `path`, then
// renames it to `path`. If write throws, the temporary is removed and the exception
// propagates; `path` is untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp_path)>& write);

// Convenience: atomically write a text file.
void write_text_atomically(const std::string& path, const std::string& text);

// Error(Usage) naming both paths if an output names the same file as an input or as
// another output (after resolving ".", ".." and symbolic links; hard links to an
// existing input count too). Empty paths and "-" (standard input/output) are skipped.
void require_distinct_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

// Error(Io) naming `path` unless its folder exists and is writable (checked before
// long work whose result could not be written; the write itself is still checked).
void require_writable_folder(const std::string& path);

// Reads a whole text file; throws Error(Input) naming the file if it cannot.
std::string read_text_file(const std::string& path);

}  // namespace shearagg
