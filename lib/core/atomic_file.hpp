// Write-then-rename: every output file of the project is written to a temporary
// file in the target folder and renamed into place only when complete, so an
// interrupted or failing tool never leaves a truncated output behind.
#pragma once
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace shearagg {

// Calls write(tmp_path) with a unique temporary path in the folder of `path`, then
// renames it to `path`. If write throws, the temporary is removed and the exception
// propagates; `path` is untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp_path)>& write);

// Convenience: atomically write a text file.
void write_text_atomically(const std::string& path, const std::string& text);

// Several text files (path, contents) written as one output: each goes to a temporary file
// beside its target, and only when every one is complete are they renamed into place. If a
// folder is missing, a target is a folder or a write fails, the temporaries are removed and
// no target is touched (Error(Io)); should a rename still fail, the targets already renamed
// are removed too, so a failure never leaves some of the outputs behind.
void write_text_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

// Error(Usage) naming both paths if an output names the same file as an input or as
// another output (after resolving ".", ".." and symbolic links; hard links to an
// existing input count too). Empty paths and "-" (standard input/output) are skipped.
void require_distinct_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

// True if a and b name the same file: equal after resolving ".", ".." and symbolic links,
// or two names (hard links) of one existing file.
bool same_file(const std::string& a, const std::string& b);

// Error(Usage) naming both paths if two inputs name the same file (same_file).
void require_distinct_inputs(const std::vector<std::string>& inputs);

// Error(Io) naming `path` unless its folder exists and is writable (checked before
// long work whose result could not be written; the write itself is still checked).
void require_writable_folder(const std::string& path);

// Reads a whole text file; throws Error(Input) naming the file if it cannot.
std::string read_text_file(const std::string& path);

}  // namespace shearagg
